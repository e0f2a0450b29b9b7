/// Tests of the strict scenario reader (scenario.h): the shipped scenarios parse, and every
/// malformed input is rejected with a message naming the key.

#include "legged_nmpc/runner/scenario.h"
#include "legged_nmpc/common/config.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "legged_nmpc/ocp/gait/gait.h"

namespace legged_nmpc {
namespace {

const std::vector<std::string> kGaits = {"stance", "trot", "pace"};

Scenario parse(const std::string& text) {
  return parseScenario(ConfigNode::loadString(text, "bad.yaml"), kGaits);
}

// The message of the ConfigError thrown for @p text ("" if none).
std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioTest, FullExampleOfTheIssueParses) {
  const Scenario s = parse(R"(
duration: 20.0
seed: 3
commands:
  - {t: 0.0, gait: stance, vx: 0.0, vy: 0.0, wz: 0.0}
  - {t: 2.0, gait: trot, vx: 0.5}
  - {t: 5.0, wz: -0.2}
pushes:
  - {t: 10.0, duration: 0.2, force: [0.0, 100.0, 0.0]}
model_mismatch: {base_mass_add: 2.5}
floor_friction: 0.6
sensor_noise: true
mpc: {rate_hz: 50, sqp_iterations: 2, latency_ms: 20, dynamics: full, friction_coefficient: 0.4}
)");
  EXPECT_EQ(s.duration, 20.0);
  EXPECT_EQ(s.seed, 3);
  ASSERT_EQ(s.commands.size(), 3u);
  EXPECT_EQ(s.commands[1].gait, "trot");
  EXPECT_EQ(s.commands[1].vx, 0.5);
  EXPECT_EQ(s.commands[1].vy, 0.0);  // omitted → 0
  EXPECT_EQ(s.commands[2].gait, "");  // omitted → keep the gait
  EXPECT_EQ(s.commands[2].wz, -0.2);
  ASSERT_EQ(s.pushes.size(), 1u);
  EXPECT_EQ(s.pushes[0].force.y(), 100.0);
  EXPECT_EQ(s.base_mass_add, 2.5);
  EXPECT_EQ(*s.floor_friction, 0.6);
  EXPECT_TRUE(s.sensor_noise);
  EXPECT_EQ(*s.mpc.rate_hz, 50.0);
  EXPECT_EQ(*s.mpc.sqp_iterations, 2);
  EXPECT_EQ(*s.mpc.latency_ms, 20.0);
  EXPECT_EQ(*s.mpc.dynamics, "full");
  EXPECT_EQ(*s.mpc.friction_coefficient, 0.4);
  EXPECT_EQ(s.commandAt(1.0), &s.commands[0]);
  EXPECT_EQ(s.commandAt(7.0), &s.commands[2]);
}

TEST(ScenarioTest, OnlyDurationIsRequired) {
  const Scenario s = parse("duration: 1.5\n");
  EXPECT_EQ(s.duration, 1.5);
  EXPECT_TRUE(s.commands.empty());
  EXPECT_FALSE(s.floor_friction.has_value());
  EXPECT_FALSE(s.mpc.rate_hz.has_value());
  EXPECT_EQ(s.commandAt(1.0), nullptr);
}

TEST(ScenarioTest, EveryErrorNamesTheKey) {
  struct Case {
    const char* text;
    const char* key;
  };
  const Case cases[] = {
      {"seed: 1\n", "duration"},
      {"duration: -1\n", "duration"},
      {"duration: ten\n", "duration"},
      {"duration: 5\nspeed: 1\n", "speed"},
      {"duration: 5\nseed: 1.5\n", "seed"},
      {"duration: 5\ncommands: {t: 0}\n", "commands"},
      {"duration: 5\ncommands:\n  - {t: 0, gait: gallop}\n", "commands[0].gait"},
      {"duration: 5\ncommands:\n  - {t: 0, vz: 1}\n", "vz"},
      {"duration: 5\ncommands:\n  - {t: 2}\n  - {t: 1}\n", "commands[1].t"},
      {"duration: 5\ncommands:\n  - {t: 6}\n", "commands[0].t"},
      {"duration: 5\ncommands:\n  - {gait: trot}\n", "commands[0].t"},
      {"duration: 5\ncommands:\n  - {t: 0, vx: fast}\n", "commands[0].vx"},
      {"duration: 5\npushes:\n  - {t: 1, duration: 0, force: [0, 1, 0]}\n",
       "pushes[0].duration"},
      {"duration: 5\npushes:\n  - {t: 1, duration: 0.1, force: [0, 1]}\n", "pushes[0].force"},
      {"duration: 5\npushes:\n  - {t: 1, duration: 0.1}\n", "pushes[0].force"},
      {"duration: 5\npushes:\n  - {t: 5, duration: 0.1, force: [0, 1, 0]}\n", "pushes[0].t"},
      // Out of order, and overlapping the previous push (the simulator holds one at a time).
      {"duration: 5\npushes:\n  - {t: 3, duration: 0.1, force: [0, 1, 0]}\n"
       "  - {t: 1.5, duration: 0.1, force: [1, 0, 0]}\n",
       "pushes[1].t"},
      {"duration: 5\npushes:\n  - {t: 1, duration: 0.5, force: [0, 1, 0]}\n"
       "  - {t: 1.2, duration: 0.1, force: [1, 0, 0]}\n",
       "pushes[1].t"},
      {"duration: 5\ncommands:\n  - {t: 5, vx: 1}\n", "commands[0].t"},
      {"duration: 5\nseed: 1\nduration: 6\n", "duration"},
      {"duration: 5\nmodel_mismatch: {base_mass: 1}\n", "base_mass"},
      {"duration: 5\nfloor_friction: 0\n", "floor_friction"},
      {"duration: 5\nsensor_noise: maybe\n", "sensor_noise"},
      {"duration: 5\nmpc: {rate_hz: 0}\n", "mpc.rate_hz"},
      {"duration: 5\nmpc: {sqp_iterations: 0}\n", "mpc.sqp_iterations"},
      {"duration: 5\nmpc: {latency_ms: -5}\n", "mpc.latency_ms"},
      {"duration: 5\nmpc: {dynamics: rigid}\n", "mpc.dynamics"},
      {"duration: 5\nmpc: {friction_coefficient: -0.3}\n", "mpc.friction_coefficient"},
      {"duration: 5\nmpc: {threads: 2}\n", "threads"},
  };
  for (const Case& c : cases) {
    const std::string message = errorOf(c.text);
    EXPECT_NE(message.find(c.key), std::string::npos)
        << "input:\n" << c.text << "message: " << message;
    EXPECT_NE(message.find("bad.yaml"), std::string::npos) << message;
  }
}

// sensor_noise: a boolean, or a map {scale: s} that switches the model on scaled by s (>= 0).
TEST(ScenarioTest, SensorNoiseIsABooleanOrAScale) {
  const Scenario off = parse("duration: 1\nsensor_noise: false\n");
  EXPECT_FALSE(off.sensor_noise);
  EXPECT_EQ(off.sensor_noise_scale, 1.0);
  const Scenario on = parse("duration: 1\nsensor_noise: true\n");
  EXPECT_TRUE(on.sensor_noise);
  EXPECT_EQ(on.sensor_noise_scale, 1.0);
  const Scenario scaled = parse("duration: 1\nsensor_noise: {scale: 2.0}\n");
  EXPECT_TRUE(scaled.sensor_noise);
  EXPECT_EQ(scaled.sensor_noise_scale, 2.0);
  const Scenario zero = parse("duration: 1\nsensor_noise: {scale: 0}\n");
  EXPECT_TRUE(zero.sensor_noise);
  EXPECT_EQ(zero.sensor_noise_scale, 0.0);
  const Scenario absent = parse("duration: 1\n");
  EXPECT_FALSE(absent.sensor_noise);
  EXPECT_EQ(absent.sensor_noise_scale, 1.0);

  const std::pair<const char*, const char*> bad[] = {
      {"sensor_noise: {scale: -1}", "sensor_noise.scale': must be >= 0"},
      {"sensor_noise: {scale: .inf}", "sensor_noise.scale"},
      {"sensor_noise: {scale: .nan}", "sensor_noise.scale"},
      {"sensor_noise: {scale: big}", "sensor_noise.scale"},
      {"sensor_noise: {}", "sensor_noise.scale': missing"},
      {"sensor_noise: {scale: 2, seed: 3}", "sensor_noise.seed': unknown key"},
      {"sensor_noise: {scale: 2, scale: 3}", "sensor_noise.scale': key given twice"},
      {"sensor_noise: [2.0]", "sensor_noise': expected true, false or a map {scale"},
      {"sensor_noise: 2.0", "sensor_noise': expected true, false or a map {scale"},
  };
  for (const auto& [text, expected] : bad) {
    const std::string message = errorOf(std::string("duration: 1\n") + text + "\n");
    EXPECT_NE(message.find(expected), std::string::npos) << text << " -> " << message;
    EXPECT_NE(message.find("bad.yaml"), std::string::npos) << message;
  }
}

// estimator: one of the known names; absent = "" (the default of the estimator settings).
TEST(ScenarioTest, EstimatorIsOneOfTheKnownNames) {
  EXPECT_EQ(parse("duration: 1\n").estimator, "");
  for (const std::string& name : scenarioEstimatorNames()) {
    EXPECT_EQ(parse("duration: 1\nestimator: " + name + "\n").estimator, name);
  }
  EXPECT_EQ(scenarioEstimatorNames(),
            (std::vector<std::string>{"invariant_ekf", "linear_kf", "ground_truth"}));
  const std::string unknown = errorOf("duration: 1\nestimator: kalman\n");
  EXPECT_NE(unknown.find("bad.yaml: key 'estimator': unknown estimator 'kalman'"),
            std::string::npos)
      << unknown;
  EXPECT_NE(unknown.find("invariant_ekf, linear_kf, ground_truth"), std::string::npos) << unknown;
  const std::string not_a_name = errorOf("duration: 1\nestimator: [linear_kf]\n");
  EXPECT_NE(not_a_name.find("key 'estimator'"), std::string::npos) << not_a_name;
  EXPECT_NE(errorOf("duration: 1\nestimator: ''\n").find("key 'estimator'"), std::string::npos);
}

TEST(ScenarioTest, MissingFileIsNamed) {
  try {
    loadScenario("/nonexistent/scenario.yaml", kGaits);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scenario.yaml"), std::string::npos);
  }
}

// Every file in config/scenarios/ parses against the shipped gait library (gaits.yaml), so a
// scenario naming a gait that does not exist fails here, not in the middle of a run.
TEST(ScenarioTest, EveryShippedScenarioParses) {
  const std::string root = LEGGED_NMPC_SOURCE_DIR;
  const std::vector<std::string> gaits =
      loadGaitLibrary(root + "/config/anymal_c/gaits.yaml").names();
  ASSERT_GE(gaits.size(), 12u);
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(root + "/config/scenarios")) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  // The acceptance scenarios of the closed-loop tests are among them.
  for (const char* name : {"stand", "trot_in_place", "trot_forward", "trot_fast", "trot_lateral",
                           "trot_turn", "gait_tour", "push_lateral", "trot_forward_noisy",
                           "trot_reverse_turn", "trot_reverse_all", "trot_slippery",
                           "trot_payload"}) {
    EXPECT_NE(std::find(files.begin(), files.end(),
                        std::filesystem::path(root + "/config/scenarios/" + name + ".yaml")),
              files.end())
        << name;
  }
  for (const std::filesystem::path& file : files) {
    const Scenario s = loadScenario(file.string(), gaits);
    EXPECT_EQ(s.name, file.stem().string());
    EXPECT_GT(s.duration, 0.0);
  }
  const std::string dir = root + "/config/scenarios/";
  EXPECT_TRUE(loadScenario(dir + "trot_forward_noisy.yaml", gaits).sensor_noise);
  EXPECT_FALSE(loadScenario(dir + "trot_forward.yaml", gaits).sensor_noise);
  // The gait check is on: a gait the library does not have is an error naming it.
  const std::string typo = ::testing::TempDir() + "/typo.yaml";
  {
    std::ofstream out(typo);
    out << "duration: 2\ncommands:\n  - {t: 0.0, gait: trott}\n";
  }
  try {
    loadScenario(typo, gaits);
    ADD_FAILURE() << "an unknown gait was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("trott"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace legged_nmpc
