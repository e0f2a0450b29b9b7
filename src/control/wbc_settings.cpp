#include "legged_nmpc/control/wbc_settings.h"
#include "legged_nmpc/common/config.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace legged_nmpc {
namespace {

void require(bool ok, const std::string& field, const std::string& expectation, double value) {
  if (ok) return;
  std::ostringstream msg;
  msg << "WbcSettings." << field << ": expected " << expectation << ", got " << value;
  throw std::invalid_argument(msg.str());
}

void requireGains(const JointPdGains& gains, const std::string& field) {
  static const char* kTypes[3] = {"HAA", "HFE", "KFE"};
  for (int k = 0; k < 3; ++k) {
    require(std::isfinite(gains.kp(k)) && gains.kp(k) >= 0.0,
            field + ".kp[" + kTypes[k] + "]", "a non-negative gain (N·m/rad)", gains.kp(k));
    require(std::isfinite(gains.kd(k)) && gains.kd(k) >= 0.0,
            field + ".kd[" + kTypes[k] + "]", "a non-negative gain (N·m·s/rad)", gains.kd(k));
  }
}

// Reads {kp: [3], kd: [3]} (plus @p extra keys the caller reads itself).
JointPdGains readGains(const ConfigNode& parent, const std::string& key,
                       const std::vector<std::string>& extra = {}) {
  const ConfigNode node = parent.child(key);
  if (!node.isMap()) throw ConfigError(node.where() + ": expected a map {kp, kd}");
  std::vector<std::string> keys = {"kp", "kd"};
  keys.insert(keys.end(), extra.begin(), extra.end());
  node.expectKeys(keys);
  JointPdGains gains;
  gains.kp = node.getVector("kp", 3);
  gains.kd = node.getVector("kd", 3);
  for (int k = 0; k < 3; ++k) {
    if (gains.kp(k) < 0.0 || gains.kd(k) < 0.0) {
      throw ConfigError(node.where(gains.kp(k) < 0.0 ? "kp" : "kd") +
                        ": expected non-negative gains (HAA, HFE, KFE)");
    }
  }
  return gains;
}

double readNonNegative(const ConfigNode& node, const std::string& key, const char* unit) {
  const double value = node.get<double>(key);
  if (value < 0.0) {
    throw ConfigError(node.where(key) + ": expected a non-negative value (" + unit + "), got " +
                      std::to_string(value));
  }
  return value;
}

}  // namespace

void validateWbcSettings(const WbcSettings& s) {
  requireGains(s.swing, "swing");
  requireGains(s.stance, "stance");
  requireGains(s.safe_mode.gains, "safe_mode");
  require(std::isfinite(s.policy_validity) && s.policy_validity >= 0.0, "policy_validity",
          "a non-negative time (s)", s.policy_validity);
  require(s.max_policy_age > 0.0, "max_policy_age", "a positive time (s; may be +inf)",
          s.max_policy_age);
  require(std::isfinite(s.transition_time) && s.transition_time >= 0.0, "transition_time",
          "a non-negative time (s)", s.transition_time);
  require(std::isfinite(s.safe_mode.blend_time) && s.safe_mode.blend_time >= 0.0,
          "safe_mode.blend_time", "a non-negative time (s)", s.safe_mode.blend_time);
  if (s.torque_limit) {
    require(std::isfinite(*s.torque_limit) && *s.torque_limit > 0.0, "torque_limit",
            "a positive torque (N·m)", *s.torque_limit);
  }
}

WbcSettings loadWbcSettings(const ConfigNode& node) {
  if (!node.isMap()) throw ConfigError(node.where() + ": expected a map of WBC settings");
  node.expectKeys({"swing", "stance", "use_feedback_gains", "policy_validity", "max_policy_age",
                   "transition_time", "leg_dynamics_feedforward", "swing_acceleration_feedforward",
                   "use_measured_contacts",
                   "safe_mode", "torque_limit"});
  WbcSettings s;
  s.swing = readGains(node, "swing");
  s.stance = readGains(node, "stance");
  s.use_feedback_gains = node.get<bool>("use_feedback_gains");
  s.policy_validity = readNonNegative(node, "policy_validity", "s");
  s.max_policy_age = node.get<double>("max_policy_age");
  if (!(s.max_policy_age > 0.0)) {
    throw ConfigError(node.where("max_policy_age") + ": expected a positive time (s), got " +
                      std::to_string(s.max_policy_age));
  }
  s.transition_time = readNonNegative(node, "transition_time", "s");
  s.leg_dynamics_feedforward = node.get<bool>("leg_dynamics_feedforward");
  s.swing_acceleration_feedforward = node.get<bool>("swing_acceleration_feedforward");
  s.use_measured_contacts = node.get<bool>("use_measured_contacts");
  s.safe_mode.gains = readGains(node, "safe_mode", {"blend_time"});
  s.safe_mode.blend_time = readNonNegative(node.child("safe_mode"), "blend_time", "s");
  // torque_limit: the word "urdf" or a positive number.
  const ConfigNode limit = node.child("torque_limit");
  if (limit.isScalar() && limit.yaml().Scalar() == "urdf") {
    s.torque_limit.reset();
  } else {
    const double value = node.get<double>("torque_limit");
    if (!(value > 0.0)) {
      throw ConfigError(node.where("torque_limit") +
                        ": expected 'urdf' or a positive torque (N·m), got " +
                        std::to_string(value));
    }
    s.torque_limit = value;
  }
  validateWbcSettings(s);
  return s;
}

WbcSettings loadWbcSettings(const std::string& path) {
  return loadWbcSettings(ConfigNode::loadFile(path));
}

}  // namespace legged_nmpc
