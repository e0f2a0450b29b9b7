#include "legged_nmpc/control/wbc_settings.h"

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
