#include "legged_nmpc/ocp/task_settings.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {
namespace {

template <int N>
Eigen::Matrix<double, N, 1> nonNegativeVector(const ConfigNode& node, const std::string& key) {
  const Eigen::VectorXd v = node.getVector(key, N);
  for (int i = 0; i < N; ++i) {
    if (!(v(i) >= 0.0) || !std::isfinite(v(i))) {
      throw ConfigError(node.where(key) + ": entry " + std::to_string(i) +
                        " must be a finite number >= 0");
    }
  }
  return v;
}

double positive(const ConfigNode& node, const std::string& key) {
  const double value = node.get<double>(key);
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw ConfigError(node.where(key) + ": must be a finite number > 0");
  }
  return value;
}

}  // namespace

int TaskSettings::numIntervals() const {
  return static_cast<int>(std::lround(horizon / time_step));
}

void TaskSettings::validate() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("TaskSettings: " + what);
  };
  if (!(horizon > 0.0) || !std::isfinite(horizon)) fail("horizon must be > 0");
  if (!(time_step > 0.0) || !std::isfinite(time_step)) fail("time_step must be > 0");
  if (numIntervals() < 1) fail("horizon / time_step must give at least one interval");
  auto check = [&](const auto& v, const char* name) {
    for (int i = 0; i < v.size(); ++i) {
      if (!(v(i) >= 0.0) || !std::isfinite(v(i))) fail(std::string(name) + " must be >= 0");
    }
  };
  check(weights.com_velocity, "weights.com_velocity");
  check(weights.angular_momentum, "weights.angular_momentum");
  check(weights.base_position, "weights.base_position");
  check(weights.base_orientation, "weights.base_orientation");
  check(weights.joint_positions, "weights.joint_positions");
  check(weights.contact_forces, "weights.contact_forces");
  check(weights.foot_velocities, "weights.foot_velocities");
  if (!(weights.input_scaling > 0.0)) fail("weights.input_scaling must be > 0");
  if (!(commands.max_forward_velocity > 0.0) || !(commands.max_lateral_velocity > 0.0) ||
      !(commands.max_yaw_rate > 0.0)) {
    fail("command limits must be > 0");
  }
}

CentroidalModelKind parseCentroidalModelKind(const std::string& name) {
  if (name == "srbd") return CentroidalModelKind::kSingleRigidBody;
  if (name == "full") return CentroidalModelKind::kFullCentroidal;
  if (name == "single_rigid_body" || name == "full_centroidal") {
    return centroidalModelKindFromString(name);
  }
  throw std::invalid_argument("unknown centroidal model '" + name +
                              "', expected 'srbd' or 'full'");
}

TaskSettings loadTaskSettings(const std::string& path) {
  return loadTaskSettings(ConfigNode::loadFile(path));
}

TaskSettings loadTaskSettings(const ConfigNode& root) {
  root.expectKeys({"horizon", "time_step", "centroidal_model", "cost", "barrier", "friction_cone",
                   "joint_limits", "swing_trajectory", "commands"});
  TaskSettings s;
  s.horizon = positive(root, "horizon");
  s.time_step = positive(root, "time_step");
  if (s.time_step > s.horizon) {
    throw ConfigError(root.where("time_step") + ": must not exceed the horizon");
  }
  try {
    s.centroidal_model = parseCentroidalModelKind(root.get<std::string>("centroidal_model"));
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(root.where("centroidal_model") + ": " + e.what());
  }

  const ConfigNode cost = root.child("cost");
  cost.expectKeys({"state_weights", "input_weights"});
  const ConfigNode q = cost.child("state_weights");
  q.expectKeys({"com_velocity", "angular_momentum", "base_position", "base_orientation",
                "joint_positions"});
  s.weights.com_velocity = nonNegativeVector<3>(q, "com_velocity");
  s.weights.angular_momentum = nonNegativeVector<3>(q, "angular_momentum");
  s.weights.base_position = nonNegativeVector<3>(q, "base_position");
  s.weights.base_orientation = nonNegativeVector<3>(q, "base_orientation");
  s.weights.joint_positions = nonNegativeVector<kNumJoints>(q, "joint_positions");
  const ConfigNode r = cost.child("input_weights");
  r.expectKeys({"scaling", "contact_forces", "foot_velocities"});
  s.weights.input_scaling = positive(r, "scaling");
  s.weights.contact_forces = nonNegativeVector<3 * kNumLegs>(r, "contact_forces");
  s.weights.foot_velocities = nonNegativeVector<3 * kNumLegs>(r, "foot_velocities");

  const ConfigNode barrier = root.child("barrier");
  barrier.expectKeys({"mu", "delta", "recentering"});
  // Read like loadRelaxedBarrierSettings (strict about its own two keys), because this section
  // also selects the gradient recentering.
  s.barrier.mu = positive(barrier, "mu");
  s.barrier.delta = positive(barrier, "delta");
  s.barrier_recentering = barrier.get<bool>("recentering");
  const ConfigNode cone = root.child("friction_cone");
  cone.expectKeys({"friction_coefficient", "regularization", "curvature"});
  {
    // loadFrictionConeSettings is strict about its own two keys; read them the same way here
    // because this section also selects the barrier curvature.
    s.friction_cone.friction_coefficient = positive(cone, "friction_coefficient");
    s.friction_cone.regularization = positive(cone, "regularization");
    const std::string curvature = cone.get<std::string>("curvature");
    if (curvature == "gauss_newton") {
      s.friction_cone_curvature = BarrierCurvature::kGaussNewton;
    } else if (curvature == "exact") {
      s.friction_cone_curvature = BarrierCurvature::kExact;
    } else {
      throw ConfigError(cone.where("curvature") + ": expected 'gauss_newton' or 'exact', got '" +
                        curvature + "'");
    }
  }
  const ConfigNode limits = root.child("joint_limits");
  limits.expectKeys({"position", "velocity"});
  s.joint_limits.position = limits.get<bool>("position");
  s.joint_limits.velocity = limits.get<bool>("velocity");

  s.swing = loadSwingTrajectorySettings(root.child("swing_trajectory"));

  const ConfigNode cmd = root.child("commands");
  cmd.expectKeys({"max_forward_velocity", "max_lateral_velocity", "max_yaw_rate"});
  s.commands.max_forward_velocity = positive(cmd, "max_forward_velocity");
  s.commands.max_lateral_velocity = positive(cmd, "max_lateral_velocity");
  s.commands.max_yaw_rate = positive(cmd, "max_yaw_rate");
  return s;
}

}  // namespace legged_nmpc
