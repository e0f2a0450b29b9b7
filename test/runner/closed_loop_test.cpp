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

}  // namespace
}  // namespace legged_nmpc
