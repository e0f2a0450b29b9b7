// estimator.yaml (state_estimator.h): read strictly, section by section, each section a flat
// map of numbers (and a few booleans) that must hold exactly the keys of its settings struct.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "legged_nmpc/estimation/state_estimator.h"
#include "legged_nmpc/common/config.h"

namespace legged_nmpc {
namespace {

struct Field {
  const char* key;
  double* value;
};
struct Flag {
  const char* key;
  bool* value;
};

// Reads every key of @p fields / @p flags (all required, no others allowed) from the map
// @p parent.@p section.
void readSection(const ConfigNode& parent, const std::string& section,
                 const std::vector<Field>& fields, const std::vector<Flag>& flags = {},
                 const std::vector<std::string>& subsections = {}) {
  const ConfigNode node = parent.child(section);
  if (!node.isMap()) throw ConfigError(node.where() + ": expected a map");
  std::vector<std::string> keys = subsections;
  for (const Field& f : fields) keys.emplace_back(f.key);
  for (const Flag& f : flags) keys.emplace_back(f.key);
  node.expectKeys(keys);
  for (const Field& f : fields) {
    *f.value = node.get<double>(f.key);
    if (!std::isfinite(*f.value)) throw ConfigError(node.where(f.key) + ": must be finite");
  }
  for (const Flag& f : flags) *f.value = node.get<bool>(f.key);
}

}  // namespace

EstimatorSettings loadEstimatorSettings(const ConfigNode& root) {
  if (!root.isMap()) throw ConfigError(root.where() + ": expected a map of estimator settings");
  root.expectKeys(
      {"estimator", "max_dt", "foot_sole_offset", "invariant_ekf", "linear_kf", "contact"});
  EstimatorSettings s;
  try {
    s.kind = estimatorKindFromString(root.get<std::string>("estimator"));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(root.where("estimator") + ": " + e.what());
  }
  s.max_dt = root.get<double>("max_dt");
  s.foot_sole_offset = root.getVector("foot_sole_offset", 3);
  InvariantEkfSettings& ie = s.invariant_ekf;
  readSection(root, "invariant_ekf",
              {{"gyro_noise", &ie.gyro_noise},
               {"accel_noise", &ie.accel_noise},
               {"gyro_bias_walk", &ie.gyro_bias_walk},
               {"accel_bias_walk", &ie.accel_bias_walk},
               {"foot_slip_noise", &ie.foot_slip_noise},
               {"kinematics_noise", &ie.kinematics_noise},
               {"encoder_noise", &ie.encoder_noise},
               {"init_orientation", &ie.init_orientation},
               {"init_velocity", &ie.init_velocity},
               {"init_position", &ie.init_position},
               {"init_gyro_bias", &ie.init_gyro_bias},
               {"init_accel_bias", &ie.init_accel_bias},
               {"flat_ground_noise", &ie.flat_ground_noise},
               {"innovation_gate", &ie.innovation_gate}},
              {{"estimate_biases", &ie.estimate_biases}, {"flat_ground", &ie.flat_ground}},
              {"divergence_steps"});
  ie.divergence_steps = root.child("invariant_ekf").get<int>("divergence_steps");
  LinearKfSettings& lk = s.linear_kf;
  readSection(root, "linear_kf",
              {{"accel_noise", &lk.accel_noise},
               {"foot_process_noise", &lk.foot_process_noise},
               {"swing_foot_noise", &lk.swing_foot_noise},
               {"kinematics_noise", &lk.kinematics_noise},
               {"foot_velocity_noise", &lk.foot_velocity_noise},
               {"foot_height_noise", &lk.foot_height_noise},
               {"ground_height", &lk.ground_height},
               {"init_position_std", &lk.init_position_std},
               {"init_velocity_std", &lk.init_velocity_std},
               {"init_foot_std", &lk.init_foot_std},
               {"nominal_tilt_std", &lk.nominal_tilt_std},
               {"init_yaw_std", &lk.init_yaw_std},
               {"yaw_bias_std", &lk.yaw_bias_std}},
              {{"compensate_base_acceleration", &lk.compensate_base_acceleration}}, {"attitude"});
  AttitudeFilterSettings& at = lk.attitude;
  readSection(root.child("linear_kf"), "attitude",
              {{"kp", &at.kp},
               {"ki", &at.ki},
               {"accel_gate", &at.accel_gate},
               {"max_bias", &at.max_bias},
               {"gravity", &at.gravity}});
  ContactDetectorSettings& c = s.contact;
  readSection(root, "contact",
              {{"force_center", &c.force_center},
               {"force_scale", &c.force_scale},
               {"plan_confidence", &c.plan_confidence},
               {"on_threshold", &c.on_threshold},
               {"off_threshold", &c.off_threshold},
               {"acceleration_filter_time", &c.acceleration_filter_time}});
  try {
    validateEstimatorSettings(s);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(root.file() + ": " + e.what());
  }
  return s;
}

EstimatorSettings loadEstimatorSettings(const std::string& path) {
  return loadEstimatorSettings(ConfigNode::loadFile(path));
}

}  // namespace legged_nmpc
