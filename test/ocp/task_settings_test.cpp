#include "legged_nmpc/ocp/task_settings.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "legged_nmpc/common/config.h"
#include "ocp/locomotion_test_setup.h"

namespace legged_nmpc {
namespace {

std::string taskYaml() {
  std::ifstream in(test::sourcePath("config/anymal_c/task.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TaskSettings loadText(const std::string& text) {
  return loadTaskSettings(ConfigNode::loadString(text, "task.yaml"));
}

void expectError(const std::string& text, const std::string& fragment) {
  try {
    loadText(text);
    ADD_FAILURE() << "no error, expected one mentioning '" << fragment << "'";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("task.yaml"), std::string::npos) << e.what();
  }
}

TEST(TaskSettings, FileHoldsTheReferenceValues) {
  const TaskSettings s = loadTaskSettings(test::sourcePath("config/anymal_c/task.yaml"));
  EXPECT_EQ(s.horizon, 1.0);
  EXPECT_EQ(s.time_step, 0.015);
  EXPECT_EQ(s.numIntervals(), 67);
  // The one owner of the MPC's model kind: the full centroidal model (task.yaml says why).
  EXPECT_EQ(s.centroidal_model, CentroidalModelKind::kFullCentroidal);
  EXPECT_EQ(s.weights.com_velocity, Eigen::Vector3d(15, 15, 30));
  EXPECT_EQ(s.weights.angular_momentum, Eigen::Vector3d(5, 10, 10));
  EXPECT_EQ(s.weights.base_position, Eigen::Vector3d(500, 500, 500));
  EXPECT_EQ(s.weights.base_orientation, Eigen::Vector3d(100, 200, 200));
  EXPECT_EQ(s.weights.joint_positions, (Eigen::Matrix<double, 12, 1>::Constant(20.0)));
  EXPECT_EQ(s.weights.input_scaling, 1e-3);
  EXPECT_EQ(s.weights.contact_forces, (Eigen::Matrix<double, 12, 1>::Constant(1.0)));
  EXPECT_EQ(s.weights.foot_velocities, (Eigen::Matrix<double, 12, 1>::Constant(5000.0)));
  EXPECT_EQ(s.barrier.mu, 0.1);
  EXPECT_EQ(s.barrier.delta, 5.0);
  EXPECT_TRUE(s.barrier_recentering);
  EXPECT_EQ(s.friction_cone.friction_coefficient, 0.5);
  EXPECT_EQ(s.friction_cone.regularization, 25.0);
  EXPECT_EQ(s.friction_cone_curvature, BarrierCurvature::kGaussNewton);
  EXPECT_TRUE(s.joint_limits.position);
  EXPECT_TRUE(s.joint_limits.velocity);
  EXPECT_EQ(s.swing.liftoff_velocity, 0.2);
  EXPECT_EQ(s.swing.touchdown_velocity, -0.4);
  EXPECT_EQ(s.swing.swing_height, 0.1);
  EXPECT_EQ(s.commands.max_forward_velocity, 1.0);
  // The aggregate's defaults are the file's values.
  const TaskSettings d;
  EXPECT_EQ(d.weights.foot_velocities, s.weights.foot_velocities);
  EXPECT_EQ(d.horizon, s.horizon);
  EXPECT_EQ(d.centroidal_model, s.centroidal_model);
  EXPECT_EQ(d.barrier.delta, s.barrier.delta);
  EXPECT_EQ(d.barrier_recentering, s.barrier_recentering);
}

// Every key with a value other than the default (TaskSettings{}), the vector entries all
// distinct, so a loader that ignored a key or read a vector out of order fails. Each written
// value is first checked to differ from the default.
TEST(TaskSettings, EveryKeyIsReadWithANonDefaultValue) {
  const TaskSettings s = loadText(R"(
horizon: 1.2
time_step: 0.02
centroidal_model: srbd
cost:
  state_weights:
    com_velocity: [11.0, 12.0, 13.0]
    angular_momentum: [6.0, 7.0, 8.0]
    base_position: [501.0, 502.0, 503.0]
    base_orientation: [101.0, 102.0, 103.0]
    joint_positions: [21.0, 22.0, 23.0, 24.0, 25.0, 26.0, 27.0, 28.0, 29.0, 30.0, 31.0, 32.0]
  input_weights:
    scaling: 2.0e-3
    contact_forces: [1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8, 1.9, 2.1, 2.2, 2.3]
    foot_velocities: [4001.0, 4002.0, 4003.0, 4004.0, 4005.0, 4006.0,
                      4007.0, 4008.0, 4009.0, 4010.0, 4011.0, 4012.0]
barrier:
  mu: 0.15
  delta: 4.0
  recentering: false
friction_cone:
  friction_coefficient: 0.6
  regularization: 20.0
  curvature: exact
joint_limits:
  position: false
  velocity: false
swing_trajectory:
  liftoff_velocity: 0.25
  touchdown_velocity: -0.35
  swing_height: 0.12
  swing_time_scale: 0.18
  touchdown_after_horizon: 0.25
  position_error_gain: 15.0
commands:
  max_forward_velocity: 0.9
  max_lateral_velocity: 0.45
  max_yaw_rate: 0.8
)");
  const TaskSettings d;
  // A scalar read into @p got: differs from the default @p def, equals @p want.
  const auto check = [](double got, double def, double want, const char* key) {
    EXPECT_NE(def, want) << key << ": the test value must not be the default";
    EXPECT_EQ(got, want) << key;
  };
  check(s.horizon, d.horizon, 1.2, "horizon");
  check(s.time_step, d.time_step, 0.02, "time_step");
  EXPECT_NE(d.centroidal_model, CentroidalModelKind::kSingleRigidBody);
  EXPECT_EQ(s.centroidal_model, CentroidalModelKind::kSingleRigidBody);
  const auto checkVector = [](const Eigen::VectorXd& got, const Eigen::VectorXd& def,
                              double first, double step, const char* key) {
    ASSERT_EQ(got.size(), def.size()) << key;
    for (Eigen::Index i = 0; i < got.size(); ++i) {
      // Entries first, first + step, ... (the contact forces skip 2.0, see the YAML).
      double want = first + step * static_cast<double>(i);
      if (std::string(key) == "contact_forces" && i >= 9) want += step;
      EXPECT_NE(def(i), want) << key << "[" << i << "]";
      EXPECT_NEAR(got(i), want, 1e-12) << key << "[" << i << "]";
    }
  };
  checkVector(s.weights.com_velocity, d.weights.com_velocity, 11.0, 1.0, "com_velocity");
  checkVector(s.weights.angular_momentum, d.weights.angular_momentum, 6.0, 1.0,
              "angular_momentum");
  checkVector(s.weights.base_position, d.weights.base_position, 501.0, 1.0, "base_position");
  checkVector(s.weights.base_orientation, d.weights.base_orientation, 101.0, 1.0,
              "base_orientation");
  checkVector(s.weights.joint_positions, d.weights.joint_positions, 21.0, 1.0, "joint_positions");
  check(s.weights.input_scaling, d.weights.input_scaling, 2e-3, "scaling");
  checkVector(s.weights.contact_forces, d.weights.contact_forces, 1.1, 0.1, "contact_forces");
  checkVector(s.weights.foot_velocities, d.weights.foot_velocities, 4001.0, 1.0,
              "foot_velocities");
  check(s.barrier.mu, d.barrier.mu, 0.15, "barrier.mu");
  check(s.barrier.delta, d.barrier.delta, 4.0, "barrier.delta");
  EXPECT_TRUE(d.barrier_recentering);
  EXPECT_FALSE(s.barrier_recentering);
  check(s.friction_cone.friction_coefficient, d.friction_cone.friction_coefficient, 0.6,
        "friction_coefficient");
  check(s.friction_cone.regularization, d.friction_cone.regularization, 20.0, "regularization");
  EXPECT_NE(d.friction_cone_curvature, BarrierCurvature::kExact);
  EXPECT_EQ(s.friction_cone_curvature, BarrierCurvature::kExact);
  EXPECT_TRUE(d.joint_limits.position);
  EXPECT_TRUE(d.joint_limits.velocity);
  EXPECT_FALSE(s.joint_limits.position);
  EXPECT_FALSE(s.joint_limits.velocity);
  check(s.swing.liftoff_velocity, d.swing.liftoff_velocity, 0.25, "liftoff_velocity");
  check(s.swing.touchdown_velocity, d.swing.touchdown_velocity, -0.35, "touchdown_velocity");
  check(s.swing.swing_height, d.swing.swing_height, 0.12, "swing_height");
  check(s.swing.swing_time_scale, d.swing.swing_time_scale, 0.18, "swing_time_scale");
  check(s.swing.touchdown_after_horizon, d.swing.touchdown_after_horizon, 0.25,
        "touchdown_after_horizon");
  check(s.swing.position_error_gain, d.swing.position_error_gain, 15.0, "position_error_gain");
  check(s.commands.max_forward_velocity, d.commands.max_forward_velocity, 0.9,
        "max_forward_velocity");
  check(s.commands.max_lateral_velocity, d.commands.max_lateral_velocity, 0.45,
        "max_lateral_velocity");
  check(s.commands.max_yaw_rate, d.commands.max_yaw_rate, 0.8, "max_yaw_rate");
}

TEST(TaskSettings, StrictErrorsNameFileAndKey) {
  const std::string good = taskYaml();
  ASSERT_NO_THROW(loadText(good));
  expectError(std::regex_replace(good, std::regex("horizon: 1.0"), "horizont: 1.0"), "horizon");
  expectError(good + "\nextra_key: 1\n", "extra_key");
  expectError(std::regex_replace(good, std::regex("centroidal_model: full"),
                                 "centroidal_model: rigid"),
              "centroidal_model");
  expectError(std::regex_replace(good, std::regex("com_velocity: \\[15.0, 15.0, 30.0\\]"),
                                 "com_velocity: [15.0, 15.0]"),
              "com_velocity");
  expectError(std::regex_replace(good, std::regex("joint_positions: \\[20.0, 20.0, 20.0,"),
                                 "joint_positions: [20.0, 20.0,"),
              "joint_positions");
  expectError(std::regex_replace(good, std::regex("scaling: 1.0e-3"), "scaling: -1"), "scaling");
  expectError(std::regex_replace(good, std::regex("mu: 0.1"), "mu: abc"), "mu");
  expectError(std::regex_replace(good, std::regex("delta: 5.0"), "delta: 0"), "delta");
  expectError(std::regex_replace(good, std::regex("recentering: true"), "recentering: maybe"),
              "recentering");
  expectError(std::regex_replace(good, std::regex("curvature: gauss_newton"), "curvature: newton"),
              "curvature");
  expectError(std::regex_replace(good, std::regex("position: true"), "position: maybe"),
              "position");
  expectError(std::regex_replace(good, std::regex("  swing_height: 0.1\n"), ""), "swing_height");
  expectError(std::regex_replace(good, std::regex("max_yaw_rate: 1.0"), "max_yaw_rate: 0"),
              "max_yaw_rate");
  expectError(std::regex_replace(good, std::regex("time_step: 0.015"), "time_step: 2.0"),
              "time_step");
}

TEST(TaskSettings, ModelKindNames) {
  EXPECT_EQ(parseCentroidalModelKind("srbd"), CentroidalModelKind::kSingleRigidBody);
  EXPECT_EQ(parseCentroidalModelKind("full"), CentroidalModelKind::kFullCentroidal);
  EXPECT_EQ(parseCentroidalModelKind("full_centroidal"), CentroidalModelKind::kFullCentroidal);
  EXPECT_THROW(parseCentroidalModelKind("x"), std::invalid_argument);
  TaskSettings s;
  s.time_step = -1.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
