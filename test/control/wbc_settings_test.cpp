#include "legged_nmpc/control/wbc_settings.h"
#include "legged_nmpc/common/config.h"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace legged_nmpc {
namespace {

const std::string kShipped = std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/wbc.yaml";

std::string shippedText() {
  std::ifstream in(kShipped);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// The shipped text with the line starting with @p key (after indentation) replaced.
std::string withLine(const std::string& key, const std::string& replacement) {
  std::istringstream in(shippedText());
  std::string line, out;
  bool replaced = false;
  while (std::getline(in, line)) {
    const std::size_t first = line.find_first_not_of(' ');
    if (!replaced && first != std::string::npos && line.compare(first, key.size(), key) == 0) {
      out += replacement + "\n";
      replaced = true;
    } else {
      out += line + "\n";
    }
  }
  EXPECT_TRUE(replaced) << "no line starts with " << key;
  return out;
}

std::string errorOf(const std::string& text) {
  try {
    loadWbcSettings(ConfigNode::loadString(text, "wbc_test.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(WbcSettings, ShippedFileEqualsTheDocumentedDefaults) {
  const WbcSettings loaded = loadWbcSettings(kShipped);
  const WbcSettings defaults;
  EXPECT_EQ(loaded.swing.kp, defaults.swing.kp);
  EXPECT_EQ(loaded.swing.kd, defaults.swing.kd);
  EXPECT_EQ(loaded.stance.kp, defaults.stance.kp);
  EXPECT_EQ(loaded.stance.kd, defaults.stance.kd);
  EXPECT_EQ(loaded.use_feedback_gains, defaults.use_feedback_gains);
  EXPECT_EQ(loaded.policy_validity, defaults.policy_validity);
  EXPECT_EQ(loaded.max_policy_age, defaults.max_policy_age);
  EXPECT_EQ(loaded.transition_time, defaults.transition_time);
  EXPECT_EQ(loaded.leg_dynamics_feedforward, defaults.leg_dynamics_feedforward);
  EXPECT_EQ(loaded.swing_acceleration_feedforward, defaults.swing_acceleration_feedforward);
  EXPECT_EQ(loaded.use_measured_contacts, defaults.use_measured_contacts);
  EXPECT_EQ(loaded.safe_mode.gains.kp, defaults.safe_mode.gains.kp);
  EXPECT_EQ(loaded.safe_mode.gains.kd, defaults.safe_mode.gains.kd);
  EXPECT_EQ(loaded.safe_mode.blend_time, defaults.safe_mode.blend_time);
  EXPECT_FALSE(loaded.torque_limit.has_value());  // 'urdf'
}

// Every key with a value other than the default (WbcSettings{}), each gain entry distinct, so
// a loader that ignored a key, swapped kp / kd or swing / stance, or read a vector out of order
// fails here. The defaults are checked to differ first.
TEST(WbcSettings, EveryKeyIsReadWithANonDefaultValue) {
  const WbcSettings s = loadWbcSettings(ConfigNode::loadString(R"(
swing:
  kp: [301.0, 302.0, 303.0]
  kd: [8.1, 8.2, 8.3]
stance:
  kp: [41.0, 42.0, 43.0]
  kd: [2.1, 2.2, 2.3]
use_feedback_gains: true
policy_validity: 0.07
max_policy_age: 0.4
transition_time: 0.02
leg_dynamics_feedforward: false
swing_acceleration_feedforward: false
use_measured_contacts: true
safe_mode:
  kp: [101.0, 102.0, 103.0]
  kd: [3.1, 3.2, 3.3]
  blend_time: 1.5
torque_limit: 61.5
)", "wbc_test.yaml"));
  const WbcSettings d;
  const auto expectGains = [](const JointPdGains& got, const JointPdGains& def,
                              const Eigen::Vector3d& kp, const Eigen::Vector3d& kd,
                              const char* what) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NE(def.kp(k), kp(k)) << what;
      EXPECT_NE(def.kd(k), kd(k)) << what;
    }
    EXPECT_EQ(got.kp, kp) << what;
    EXPECT_EQ(got.kd, kd) << what;
  };
  expectGains(s.swing, d.swing, {301.0, 302.0, 303.0}, {8.1, 8.2, 8.3}, "swing");
  expectGains(s.stance, d.stance, {41.0, 42.0, 43.0}, {2.1, 2.2, 2.3}, "stance");
  expectGains(s.safe_mode.gains, d.safe_mode.gains, {101.0, 102.0, 103.0}, {3.1, 3.2, 3.3},
              "safe_mode");
  EXPECT_NE(d.use_feedback_gains, true);
  EXPECT_EQ(s.use_feedback_gains, true);
  EXPECT_NE(d.policy_validity, 0.07);
  EXPECT_EQ(s.policy_validity, 0.07);
  EXPECT_NE(d.max_policy_age, 0.4);
  EXPECT_EQ(s.max_policy_age, 0.4);
  EXPECT_NE(d.transition_time, 0.02);
  EXPECT_EQ(s.transition_time, 0.02);
  EXPECT_NE(d.leg_dynamics_feedforward, false);
  EXPECT_EQ(s.leg_dynamics_feedforward, false);
  EXPECT_NE(d.swing_acceleration_feedforward, false);
  EXPECT_EQ(s.swing_acceleration_feedforward, false);
  EXPECT_NE(d.use_measured_contacts, true);
  EXPECT_EQ(s.use_measured_contacts, true);
  EXPECT_NE(d.safe_mode.blend_time, 1.5);
  EXPECT_EQ(s.safe_mode.blend_time, 1.5);
  EXPECT_FALSE(d.torque_limit.has_value());
  ASSERT_TRUE(s.torque_limit.has_value());
  EXPECT_EQ(*s.torque_limit, 61.5);
}

TEST(WbcSettings, TorqueLimitIsUrdfOrAPositiveNumber) {
  const WbcSettings s =
      loadWbcSettings(ConfigNode::loadString(withLine("torque_limit:", "torque_limit: 60.5"), "x"));
  ASSERT_TRUE(s.torque_limit.has_value());
  EXPECT_EQ(*s.torque_limit, 60.5);
  EXPECT_NE(errorOf(withLine("torque_limit:", "torque_limit: -3")).find("torque_limit"),
            std::string::npos);
  EXPECT_NE(errorOf(withLine("torque_limit:", "torque_limit: urdfx")).find("torque_limit"),
            std::string::npos);
}

TEST(WbcSettings, MissingUnknownAndMalformedKeysNameFileAndKey) {
  const std::string missing = errorOf(withLine("transition_time:", ""));
  EXPECT_NE(missing.find("wbc_test.yaml"), std::string::npos) << missing;
  EXPECT_NE(missing.find("transition_time"), std::string::npos) << missing;

  const std::string unknown = errorOf(shippedText() + "swing_gain: 3\n");
  EXPECT_NE(unknown.find("wbc_test.yaml"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("swing_gain"), std::string::npos) << unknown;

  const std::string short_vector = errorOf(withLine("kp: [300.0", "  kp: [300.0, 300.0]"));
  EXPECT_NE(short_vector.find("swing.kp"), std::string::npos) << short_vector;

  const std::string bad_bool = errorOf(withLine("use_feedback_gains:", "use_feedback_gains: 3"));
  EXPECT_NE(bad_bool.find("use_feedback_gains"), std::string::npos) << bad_bool;

  const std::string negative = errorOf(withLine("policy_validity:", "policy_validity: -1"));
  EXPECT_NE(negative.find("policy_validity"), std::string::npos) << negative;

  const std::string negative_gain = errorOf(withLine("kd: [8.0", "  kd: [8.0, -1.0, 8.0]"));
  EXPECT_NE(negative_gain.find("swing"), std::string::npos) << negative_gain;
  EXPECT_NE(negative_gain.find("kd"), std::string::npos) << negative_gain;

  const std::string blend = errorOf(withLine("blend_time:", "  blend_time: nope"));
  EXPECT_NE(blend.find("safe_mode.blend_time"), std::string::npos) << blend;
}

TEST(WbcSettings, ValidationNamesTheField) {
  WbcSettings s;
  s.stance.kp(1) = -1.0;
  try {
    validateWbcSettings(s);
    FAIL() << "negative gain accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stance.kp[HFE]"), std::string::npos) << e.what();
  }
  s = WbcSettings{};
  s.torque_limit = 0.0;
  EXPECT_THROW(validateWbcSettings(s), std::invalid_argument);
  s = WbcSettings{};
  s.max_policy_age = std::numeric_limits<double>::infinity();  // allowed: no age limit
  EXPECT_NO_THROW(validateWbcSettings(s));
}

}  // namespace
}  // namespace legged_nmpc
