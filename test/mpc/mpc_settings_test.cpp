/// Tests of the strict mpc.yaml reader (mpc_settings.h).

#include "legged_nmpc/mpc/mpc_settings.h"
#include "legged_nmpc/common/config.h"

#include <gtest/gtest.h>

#include <string>

namespace legged_nmpc {
namespace {

const char* kValid = R"(
rate_hz: 100
initial_sqp_iterations: 10
sqp:
  max_iterations: 1
  num_threads: 1
  use_feedback_policy: true
  delta_tol: 1.0e-4
  cost_tol: 1.0e-4
  verbose: false
  line_search:
    g_max: 1.0e-2
    g_min: 1.0e-6
    armijo_factor: 1.0e-4
    gamma_c: 1.0e-6
    alpha_decay: 0.5
    alpha_min: 1.0e-4
latency_mode: fixed
latency_ms: 10.0
initial_gait: stance
gait_switch_lead_time: 0.3
external_force_estimate:
  gain: 0.1
  max_horizontal: 40.0
  max_vertical: 200.0
command_acceleration:
  linear: 2.5
  yaw: 3.5
)";

std::string errorOf(const std::string& text) {
  try {
    loadMpcSettings(ConfigNode::loadString(text, "mpc.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(const std::string& key, const std::string& line) {
  std::string text = kValid;
  const std::size_t at = text.find(key + ":");
  const std::size_t end = text.find('\n', at);
  return text.replace(at, end - at, line);
}

TEST(MpcSettingsTest, TheShippedFileLoadsWithTheDocumentedDefaults) {
  const MpcSettings s = loadMpcSettings(std::string(LEGGED_NMPC_SOURCE_DIR) +
                                        "/config/anymal_c/mpc.yaml");
  const MpcSettings d;
  EXPECT_EQ(s.rate_hz, d.rate_hz);
  EXPECT_EQ(s.sqp.max_iterations, 1);
  EXPECT_EQ(s.sqp.max_iterations, d.sqp.max_iterations);
  EXPECT_EQ(s.sqp.num_threads, d.sqp.num_threads);
  // The SQP tolerances and line search of the shipped file are SqpSettings' defaults.
  const SqpSettings sd;
  EXPECT_EQ(s.sqp.delta_tol, sd.delta_tol);
  EXPECT_EQ(s.sqp.cost_tol, sd.cost_tol);
  EXPECT_EQ(s.sqp.line_search.g_max, sd.line_search.g_max);
  EXPECT_EQ(s.sqp.line_search.g_min, sd.line_search.g_min);
  EXPECT_EQ(s.sqp.line_search.armijo_factor, sd.line_search.armijo_factor);
  EXPECT_EQ(s.sqp.line_search.gamma_c, sd.line_search.gamma_c);
  EXPECT_EQ(s.sqp.line_search.alpha_decay, sd.line_search.alpha_decay);
  EXPECT_EQ(s.sqp.line_search.alpha_min, sd.line_search.alpha_min);
  EXPECT_FALSE(s.sqp.verbose);
  EXPECT_EQ(s.latency_mode, LatencyMode::kFixed);
  EXPECT_EQ(s.latency_ms, d.latency_ms);
  EXPECT_EQ(s.initial_gait, "stance");
  EXPECT_EQ(s.gait_switch_lead_time, d.gait_switch_lead_time);
  EXPECT_EQ(s.command_acceleration.linear, d.command_acceleration.linear);
  EXPECT_EQ(s.command_acceleration.yaw, d.command_acceleration.yaw);
  EXPECT_EQ(d.command_acceleration.linear, kDefaultLinearCommandAcceleration);
  EXPECT_EQ(d.command_acceleration.yaw, kDefaultYawCommandAcceleration);
  EXPECT_EQ(s.external_force_estimate.gain, d.external_force_estimate.gain);
  EXPECT_EQ(s.external_force_estimate.max_horizontal, d.external_force_estimate.max_horizontal);
  EXPECT_EQ(s.external_force_estimate.max_vertical, d.external_force_estimate.max_vertical);
  // The shipped WBC does not apply gains (wbc.yaml), so the shipped MPC does not compute them;
  // the library default (MpcSettings{}) keeps them on.
  EXPECT_FALSE(s.sqp.use_feedback_policy);
  EXPECT_TRUE(d.sqp.use_feedback_policy);
}

TEST(MpcSettingsTest, ParsesEveryKey) {
  const MpcSettings s = loadMpcSettings(ConfigNode::loadString(
      replaced("  max_iterations", "  max_iterations: 4"), "mpc.yaml"));
  EXPECT_EQ(s.sqp.max_iterations, 4);
  const MpcSettings m = loadMpcSettings(
      ConfigNode::loadString(replaced("latency_mode", "latency_mode: measured"), "mpc.yaml"));
  EXPECT_EQ(m.latency_mode, LatencyMode::kMeasured);
  const MpcSettings l = loadMpcSettings(ConfigNode::loadString(
      replaced("gait_switch_lead_time", "gait_switch_lead_time: 0.45"), "mpc.yaml"));
  EXPECT_EQ(l.gait_switch_lead_time, 0.45);
  const MpcSettings a = loadMpcSettings(ConfigNode::loadString(kValid, "mpc.yaml"));
  EXPECT_EQ(a.command_acceleration.linear, 2.5);
  EXPECT_EQ(a.command_acceleration.yaw, 3.5);
}

// Every key with a value other than the default (MpcSettings{}): a loader that ignored a key
// (kept the default) fails here. The test first checks that each written value is indeed not
// the default, so it cannot pass by coincidence after a default changes.
TEST(MpcSettingsTest, EveryKeyIsReadWithANonDefaultValue) {
  const MpcSettings s = loadMpcSettings(ConfigNode::loadString(R"(
rate_hz: 50
initial_sqp_iterations: 7
sqp:
  max_iterations: 3
  num_threads: 2
  use_feedback_policy: false
  delta_tol: 2.0e-3
  cost_tol: 3.0e-5
  verbose: true
  line_search:
    g_max: 2.0e-2
    g_min: 2.0e-6
    armijo_factor: 2.0e-4
    gamma_c: 2.0e-6
    alpha_decay: 0.6
    alpha_min: 1.0e-3
latency_mode: measured
latency_ms: 17.5
initial_gait: trot
gait_switch_lead_time: 0.45
external_force_estimate:
  gain: 0.25
  max_horizontal: 33.0
  max_vertical: 111.0
command_acceleration:
  linear: 2.75
  yaw: 3.25
)", "mpc.yaml"));
  const MpcSettings d;
  EXPECT_NE(d.rate_hz, 50.0);
  EXPECT_EQ(s.rate_hz, 50.0);
  EXPECT_NE(d.initial_sqp_iterations, 7);
  EXPECT_EQ(s.initial_sqp_iterations, 7);
  // The sqp section (every SqpSettings key, line search included) lands in MpcSettings::sqp.
  EXPECT_NE(d.sqp.max_iterations, 3);
  EXPECT_EQ(s.sqp.max_iterations, 3);
  EXPECT_NE(d.sqp.num_threads, 2);
  EXPECT_EQ(s.sqp.num_threads, 2);
  EXPECT_NE(d.sqp.use_feedback_policy, false);
  EXPECT_EQ(s.sqp.use_feedback_policy, false);
  EXPECT_NE(d.sqp.delta_tol, 2e-3);
  EXPECT_EQ(s.sqp.delta_tol, 2e-3);
  EXPECT_NE(d.sqp.cost_tol, 3e-5);
  EXPECT_EQ(s.sqp.cost_tol, 3e-5);
  EXPECT_NE(d.sqp.verbose, true);
  EXPECT_EQ(s.sqp.verbose, true);
  EXPECT_NE(d.sqp.line_search.g_max, 2e-2);
  EXPECT_EQ(s.sqp.line_search.g_max, 2e-2);
  EXPECT_NE(d.sqp.line_search.g_min, 2e-6);
  EXPECT_EQ(s.sqp.line_search.g_min, 2e-6);
  EXPECT_NE(d.sqp.line_search.armijo_factor, 2e-4);
  EXPECT_EQ(s.sqp.line_search.armijo_factor, 2e-4);
  EXPECT_NE(d.sqp.line_search.gamma_c, 2e-6);
  EXPECT_EQ(s.sqp.line_search.gamma_c, 2e-6);
  EXPECT_NE(d.sqp.line_search.alpha_decay, 0.6);
  EXPECT_EQ(s.sqp.line_search.alpha_decay, 0.6);
  EXPECT_NE(d.sqp.line_search.alpha_min, 1e-3);
  EXPECT_EQ(s.sqp.line_search.alpha_min, 1e-3);
  EXPECT_NE(d.latency_mode, LatencyMode::kMeasured);
  EXPECT_EQ(s.latency_mode, LatencyMode::kMeasured);
  EXPECT_NE(d.latency_ms, 17.5);
  EXPECT_EQ(s.latency_ms, 17.5);
  EXPECT_NE(d.initial_gait, "trot");
  EXPECT_EQ(s.initial_gait, "trot");
  EXPECT_NE(d.gait_switch_lead_time, 0.45);
  EXPECT_EQ(s.gait_switch_lead_time, 0.45);
  EXPECT_NE(d.external_force_estimate.gain, 0.25);
  EXPECT_EQ(s.external_force_estimate.gain, 0.25);
  EXPECT_NE(d.external_force_estimate.max_horizontal, 33.0);
  EXPECT_EQ(s.external_force_estimate.max_horizontal, 33.0);
  EXPECT_NE(d.external_force_estimate.max_vertical, 111.0);
  EXPECT_EQ(s.external_force_estimate.max_vertical, 111.0);
  EXPECT_NE(d.command_acceleration.linear, 2.75);
  EXPECT_EQ(s.command_acceleration.linear, 2.75);
  EXPECT_NE(d.command_acceleration.yaw, 3.25);
  EXPECT_EQ(s.command_acceleration.yaw, 3.25);
}

// command_acceleration: both keys required, finite numbers > 0 (0 is not "off"); every error
// names the file and the key.
TEST(MpcSettingsTest, CommandAccelerationErrorsNameTheFileAndTheKey) {
  const auto expectError = [](const std::string& text, const std::string& key) {
    const std::string e = errorOf(text);
    EXPECT_NE(e.find("mpc.yaml"), std::string::npos) << e;
    EXPECT_NE(e.find(key), std::string::npos) << e;
  };
  const auto withLinear = [](const std::string& line) { return replaced("  linear", line); };
  const auto withYaw = [](const std::string& line) { return replaced("  yaw", line); };
  expectError(withLinear("  linear: 0"), "'command_acceleration.linear'");
  expectError(withLinear("  linear: -1.0"), "'command_acceleration.linear'");
  expectError(withLinear("  linear: .nan"), "'command_acceleration.linear'");
  expectError(withLinear("  linear: .inf"), "'command_acceleration.linear'");
  expectError(withLinear("  linear: fast"), "'command_acceleration.linear'");
  expectError(withLinear(""), "'command_acceleration.linear'");  // missing
  expectError(withYaw("  yaw: 0.0"), "'command_acceleration.yaw'");
  expectError(withYaw("  yaw: -2"), "'command_acceleration.yaw'");
  expectError(withYaw(""), "'command_acceleration.yaw'");
  expectError(std::string(kValid) + "  angular: 1.0\n", "angular");  // unknown key
  // The whole map missing, or not a map.
  std::string text = kValid;
  text.erase(text.find("command_acceleration:"));
  expectError(text, "command_acceleration");
  expectError(text + "command_acceleration: 2.0\n", "command_acceleration");
  // validate() (programmatic settings) names the field too; +inf is a step and valid there.
  MpcSettings s;
  s.command_acceleration.yaw = 0.0;
  try {
    s.validate();
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("command_acceleration.yaw"), std::string::npos);
  }
  s.command_acceleration = CommandAcceleration{};  // +inf, +inf
  EXPECT_NO_THROW(s.validate());
}

TEST(MpcSettingsTest, ExternalForceEstimateIsReadAndCheckedPerKey) {
  const MpcSettings s = loadMpcSettings(ConfigNode::loadString(kValid, "mpc.yaml"));
  EXPECT_EQ(s.external_force_estimate.gain, 0.1);
  EXPECT_EQ(s.external_force_estimate.max_horizontal, 40.0);
  EXPECT_EQ(s.external_force_estimate.max_vertical, 200.0);
  const auto expectError = [](const std::string& text, const std::string& key) {
    const std::string e = errorOf(text);
    EXPECT_NE(e.find("mpc.yaml"), std::string::npos) << e;
    EXPECT_NE(e.find(key), std::string::npos) << e;
  };
  expectError(replaced("  gain", "  gain: 1.5"), "'external_force_estimate.gain'");
  expectError(replaced("  gain", "  gain: -0.1"), "'external_force_estimate.gain'");
  expectError(replaced("  gain", "  gain: .nan"), "'external_force_estimate.gain'");
  expectError(replaced("  gain", ""), "'external_force_estimate.gain'");  // missing
  expectError(replaced("  max_horizontal", "  max_horizontal: -1"),
              "'external_force_estimate.max_horizontal'");
  expectError(replaced("  max_vertical", "  max_vertical: .inf"),
              "'external_force_estimate.max_vertical'");
  MpcSettings p;
  p.external_force_estimate.gain = 2.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.external_force_estimate.gain = 0.0;  // off is valid
  EXPECT_NO_THROW(p.validate());
}

TEST(MpcSettingsTest, EveryErrorNamesTheFileAndTheKey) {
  EXPECT_NE(errorOf(std::string(kValid) + "rate: 5\n").find("rate"), std::string::npos);
  const std::string missing = errorOf(replaced("num_threads", ""));
  EXPECT_NE(missing.find("'sqp.num_threads'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("mpc.yaml"), std::string::npos) << missing;
  const std::string nested = errorOf(replaced("    g_min", "    g_min: 1.0"));  // > g_max
  EXPECT_NE(nested.find("'sqp.line_search.g_min'"), std::string::npos) << nested;
  // The centroidal model has one owner, task.yaml: the key is unknown here.
  const std::string dyn = errorOf(std::string(kValid) + "dynamics: full\n");
  EXPECT_NE(dyn.find("'dynamics'"), std::string::npos) << dyn;
  const std::string lat = errorOf(replaced("latency_mode", "latency_mode: soon"));
  EXPECT_NE(lat.find("'latency_mode'"), std::string::npos) << lat;
  const std::string type = errorOf(replaced("  max_iterations", "  max_iterations: 1.5"));
  EXPECT_NE(type.find("'sqp.max_iterations'"), std::string::npos) << type;
  const std::string range = errorOf(replaced("rate_hz", "rate_hz: 5000"));
  EXPECT_NE(range.find("rate_hz"), std::string::npos) << range;
  const std::string neg = errorOf(replaced("latency_ms", "latency_ms: -1"));
  EXPECT_NE(neg.find("latency_ms"), std::string::npos) << neg;
  const std::string lead_missing = errorOf(replaced("gait_switch_lead_time", ""));
  EXPECT_NE(lead_missing.find("gait_switch_lead_time"), std::string::npos) << lead_missing;
  EXPECT_NE(lead_missing.find("mpc.yaml"), std::string::npos) << lead_missing;
  const std::string lead_neg =
      errorOf(replaced("gait_switch_lead_time", "gait_switch_lead_time: -0.1"));
  EXPECT_NE(lead_neg.find("gait_switch_lead_time"), std::string::npos) << lead_neg;
  EXPECT_NE(lead_neg.find("mpc.yaml"), std::string::npos) << lead_neg;
  const std::string lead_type =
      errorOf(replaced("gait_switch_lead_time", "gait_switch_lead_time: soon"));
  EXPECT_NE(lead_type.find("gait_switch_lead_time"), std::string::npos) << lead_type;
}

}  // namespace
}  // namespace legged_nmpc
