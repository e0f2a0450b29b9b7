/// Acceptance tests of issue 5: the shipped scenarios in the lockstep closed loop (MuJoCo +
/// MPC + WBC, fixed latency), judged on physics outcomes only (no timings). The bars are the
/// issue's; they are not to be loosened.

#include "legged_nmpc/runner/closed_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace legged_nmpc {
namespace {

std::string source(const std::string& relative) {
  return std::string(LEGGED_NMPC_SOURCE_DIR) + "/" + relative;
}

ClosedLoopConfig configOf(const std::string& scenario) {
  return loadClosedLoopConfig(ClosedLoopFiles::fromRoot(LEGGED_NMPC_SOURCE_DIR),
                              source("config/scenarios/" + scenario + ".yaml"));
}

RunMetrics run(const std::string& scenario) {
  ClosedLoop loop(configOf(scenario));
  const RunMetrics m = loop.run().metrics;
  std::printf("%s\n%s", scenario.c_str(), metricsToJson(m).c_str());
  return m;
}

TEST(ClosedLoopTest, Stand) {
  const ClosedLoopConfig config = configOf("stand");
  const double nominal = config.legs.nominal_base_height;
  const RunMetrics m = run("stand");
  EXPECT_FALSE(m.fell) << m.fall_reason;
  EXPECT_NEAR(m.sim_time, 10.0, 1e-6);
  EXPECT_NEAR(m.base_height.min, nominal, 0.02);
  EXPECT_NEAR(m.base_height.max, nominal, 0.02);
  EXPECT_LT(m.max_horizontal_drift, 0.05);
}

TEST(ClosedLoopTest, TrotInPlace) {
  const RunMetrics m = run("trot_in_place");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.sim_time, 20.0, 1e-6);
  EXPECT_LT(m.max_horizontal_drift, 0.3);
}

TEST(ClosedLoopTest, TrotForward) {
  const RunMetrics m = run("trot_forward");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.x(), 0.5, 0.05);
  EXPECT_LT(std::abs(m.mean_velocity.y()), 0.1);
}

TEST(ClosedLoopTest, TrotFast) {
  const RunMetrics m = run("trot_fast");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_GE(m.mean_velocity.x(), 0.85);
}

TEST(ClosedLoopTest, TrotLateral) {
  const RunMetrics m = run("trot_lateral");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.y(), 0.3, 0.15 * 0.3);
}

TEST(ClosedLoopTest, TrotTurn) {
  const RunMetrics m = run("trot_turn");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.z(), 0.5, 0.15 * 0.5);
}

TEST(ClosedLoopTest, GaitTour) {
  const RunMetrics m = run("gait_tour");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.sim_time, 38.0, 1e-6);
}

TEST(ClosedLoopTest, PushLateral) {
  const RunMetrics m = run("push_lateral");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.sim_time, 12.0, 1e-6);
}

// Full-speed reversals of several command components at once (a closed-loop sweep found them:
// with the command as a step the trot fell 0.56 / 0.59 s after the reversal). The MPC tracks
// the command with mpc.yaml's command_acceleration, and the robot stays up.
TEST(ClosedLoopTest, TrotReverseTurn) {
  const RunMetrics m = run("trot_reverse_turn");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.sim_time, 12.0, 1e-6);
}

TEST(ClosedLoopTest, TrotReverseAll) {
  const RunMetrics m = run("trot_reverse_all");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.sim_time, 12.0, 1e-6);
}

// trot_forward with the simulator's seeded sensor noise (noisy encoders and IMU reach the MPC
// and the WBC): the same bars as trot_forward.
TEST(ClosedLoopTest, TrotForwardWithSensorNoise) {
  ASSERT_TRUE(configOf("trot_forward_noisy").sim.sensor_noise);
  const RunMetrics m = run("trot_forward_noisy");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.x(), 0.5, 0.05);
  EXPECT_LT(std::abs(m.mean_velocity.y()), 0.1);
}

// The noise reaches the controllers (a noisy run leaves the clean trajectory) and is seeded:
// the same seed repeats the run bit for bit, another seed does not.
TEST(ClosedLoopTest, NoisyRunsAreSeededAndDifferFromTheCleanRun) {
  ClosedLoopConfig noisy = configOf("trot_forward_noisy");
  noisy.scenario.duration = 2.5;
  ClosedLoopConfig other_seed = noisy;
  other_seed.sim.noise_seed = noisy.sim.noise_seed + 1;
  ClosedLoopConfig clean = noisy;
  clean.sim.sensor_noise = false;
  ClosedLoop a(noisy), b(noisy), c(other_seed), d(clean);
  const ClosedLoopResult ra = a.run(), rb = b.run(), rc = c.run(), rd = d.run();
  ASSERT_EQ(ra.samples.size(), rb.samples.size());
  EXPECT_EQ(ra.samples.back().p_WB, rb.samples.back().p_WB);
  EXPECT_EQ(ra.samples.back().theta_WB, rb.samples.back().theta_WB);
  EXPECT_NE(ra.samples.back().p_WB, rc.samples.back().p_WB);
  EXPECT_NE(ra.samples.back().p_WB, rd.samples.back().p_WB);
  for (const ClosedLoopResult* r : {&ra, &rc, &rd}) EXPECT_FALSE(r->metrics.fell);
}

// A latency longer than the MPC period (25 ms at 100 Hz): the solves in flight arrive one
// after the other and the robot walks as with the default 10 ms (the latency model used to
// postpone the pending policy at every solve, so none arrived: safe mode, standing still).
TEST(ClosedLoopTest, TrotForwardWithALatencyLongerThanTheMpcPeriod) {
  ClosedLoopConfig config = configOf("trot_forward");
  config.mpc.latency_ms = 25.0;
  ClosedLoop loop(config);
  const RunMetrics m = loop.run().metrics;
  std::printf("%s", metricsToJson(m).c_str());
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_EQ(m.wbc_safe_mode_fraction, 0.0);
  EXPECT_NEAR(m.mean_velocity.x(), 0.5, 0.05);
  EXPECT_LT(std::abs(m.mean_velocity.y()), 0.1);
}

// A floor with friction 0.25 and a step to 1.0 m/s, the MPC's friction cone told the floor's
// friction (scenario key mpc.friction_coefficient).
TEST(ClosedLoopTest, TrotSlipperyWithTheFloorFrictionKnown) {
  const ClosedLoopConfig config = configOf("trot_slippery");
  EXPECT_EQ(config.task.friction_cone.friction_coefficient, 0.25);
  const RunMetrics m = run("trot_slippery");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.x(), 1.0, 0.1);
  EXPECT_LT(std::abs(m.mean_velocity.y()), 0.1);
}

// 15 kg of payload the MPC does not know about: the external-force estimate carries it (the
// run fell at 4.0 s without); with the estimate off the same run still falls, so the scenario
// keeps testing the estimate.
TEST(ClosedLoopTest, TrotPayloadCarriedByTheExternalForceEstimate) {
  const ClosedLoopConfig config = configOf("trot_payload");
  const RunMetrics m = run("trot_payload");
  EXPECT_FALSE(m.fell) << m.fall_reason << " at " << m.fall_time;
  EXPECT_NEAR(m.mean_velocity.x(), 0.5, 0.05);
  EXPECT_GE(m.base_height.min, config.legs.nominal_base_height - 0.05);
  ClosedLoopConfig off = config;
  off.mpc.external_force_estimate.gain = 0.0;
  ClosedLoop loop(off);
  EXPECT_TRUE(loop.run().metrics.fell);
}

TEST(ClosedLoopTest, FixedLatencyRunsAreBitIdentical) {
  ClosedLoopConfig config = configOf("trot_forward");
  config.scenario.duration = 2.5;
  ClosedLoop a(config), b(config);
  const ClosedLoopResult ra = a.run(), rb = b.run();
  ASSERT_EQ(ra.samples.size(), rb.samples.size());
  EXPECT_EQ(ra.samples.back().p_WB, rb.samples.back().p_WB);
  EXPECT_EQ(ra.samples.back().theta_WB, rb.samples.back().theta_WB);
}

// A WBC that applies feedback gains with an MPC that does not compute them is a configuration
// error, reported before anything runs; with the gains on both sides the loop runs.
TEST(ClosedLoopTest, FeedbackGainsMustBeComputedWhenTheWbcUsesThem) {
  ClosedLoopConfig config = configOf("trot_forward");
  config.scenario.duration = 0.5;
  config.wbc.use_feedback_gains = true;
  config.mpc.feedback_gains = false;
  try {
    ClosedLoop loop(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("use_feedback_gains"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("feedback_gains: true"), std::string::npos) << e.what();
  }
  config.mpc.feedback_gains = true;
  ClosedLoop loop(config);
  EXPECT_FALSE(loop.run().metrics.fell);
}

// A push far beyond anything physical makes MuJoCo reset its state to qpos0 at t = 0; the run
// must end there as a fall with that reason, on a clock that never jumps back (it used to go on
// from the reset state and report "no fall" after a shortened, non-monotonic run).
TEST(ClosedLoopTest, AnUnstableSimulationEndsTheRunAsAFall) {
  ClosedLoopConfig config = configOf("stand");
  config.scenario.duration = 1.5;
  ScenarioPush push;
  push.t = 0.5;
  push.duration = 0.01;
  push.force = Eigen::Vector3d(0.0, 1e13, 0.0);
  config.scenario.pushes = {push};
  ClosedLoop loop(config);
  const ClosedLoopResult result = loop.run();
  const RunMetrics& m = result.metrics;
  EXPECT_TRUE(m.fell);
  EXPECT_NE(m.fall_reason.find("unstable"), std::string::npos) << m.fall_reason;
  EXPECT_GE(m.fall_time, 0.5);
  EXPECT_LT(m.fall_time, 0.52);
  EXPECT_NEAR(m.sim_time, m.fall_time, 1e-9);
  for (std::size_t i = 1; i < result.samples.size(); ++i) {
    ASSERT_GT(result.samples[i].t, result.samples[i - 1].t) << "sample " << i;
  }
}

// Values valid on their own but not together are errors that name both files and keys: an
// MPC whose policies go stale before the next one arrives (latency + period above the WBC's
// max_policy_age) and an initial gait that gaits.yaml does not have.
TEST(ClosedLoopTest, SettingsThatDoNotFitTogetherAreErrors) {
  const ClosedLoopFiles files = ClosedLoopFiles::fromRoot(LEGGED_NMPC_SOURCE_DIR);
  const std::string dir = ::testing::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "w");
    EXPECT_NE(f, nullptr) << path;
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return path;
  };
  auto error = [](const ClosedLoopFiles& fs, const std::string& scenario) {
    try {
      loadClosedLoopConfig(fs, scenario);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string slow =
      write("latency.yaml", "duration: 2\nmpc: {latency_ms: 260}\n");
  std::string msg = error(files, slow);
  EXPECT_NE(msg.find("latency_ms"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wbc.yaml: key 'max_policy_age'"), std::string::npos) << msg;
  msg = error(files, write("rate.yaml", "duration: 2\nmpc: {rate_hz: 3}\n"));
  EXPECT_NE(msg.find("rate_hz"), std::string::npos) << msg;
  EXPECT_EQ(error(files, write("ok.yaml", "duration: 2\nmpc: {latency_ms: 200, rate_hz: 25}\n")),
            "no error");
  // With the latency measured (the solve time) only the period is known beforehand.
  const ClosedLoopConfig base = configOf("stand");
  MpcSettings measured = base.mpc;
  measured.latency_mode = LatencyMode::kMeasured;
  measured.latency_ms = 1000.0;
  EXPECT_NO_THROW(
      checkSettingsFitTogether(measured, base.wbc, base.gaits, "mpc.yaml", "wbc.yaml", "g.yaml"));
  measured.rate_hz = 3.0;
  try {
    checkSettingsFitTogether(measured, base.wbc, base.gaits, "mpc.yaml", "wbc.yaml", "g.yaml");
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mpc.yaml: keys 1 / 'rate_hz'"), std::string::npos)
        << e.what();
  }

  std::string mpc_text;
  {
    std::FILE* f = std::fopen(files.mpc_yaml.c_str(), "r");
    ASSERT_NE(f, nullptr);
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof(buffer), f)) > 0) mpc_text.append(buffer, n);
    std::fclose(f);
  }
  const std::size_t at = mpc_text.find("initial_gait: stance");
  ASSERT_NE(at, std::string::npos);
  mpc_text.replace(at, std::string("initial_gait: stance").size(), "initial_gait: stanc");
  ClosedLoopFiles typo = files;
  typo.mpc_yaml = write("mpc.yaml", mpc_text);
  msg = error(typo, write("plain.yaml", "duration: 2\n"));
  EXPECT_NE(msg.find(typo.mpc_yaml), std::string::npos) << msg;
  EXPECT_NE(msg.find("key 'initial_gait': unknown gait 'stanc'"), std::string::npos) << msg;
}

}  // namespace
}  // namespace legged_nmpc
