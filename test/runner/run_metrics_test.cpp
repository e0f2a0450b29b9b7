/// Tests of the run metrics (run_metrics.h) on synthetic logs with known answers.

#include "legged_nmpc/runner/run_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace legged_nmpc {
namespace {

// 1 kHz log of a base at 0.55 m moving along the heading yaw at speed v from t = 0, with a
// command (vx, 0, 0) given at t = 0.
std::vector<RunSample> straightLine(double seconds, double v, double yaw, double command) {
  std::vector<RunSample> log;
  const int n = static_cast<int>(std::lround(seconds * 1000.0));
  for (int i = 0; i <= n; ++i) {
    RunSample s;
    s.t = i * 1e-3;
    s.p_WB = Eigen::Vector3d(std::cos(yaw) * v * s.t, std::sin(yaw) * v * s.t, 0.55);
    s.theta_WB = Eigen::Vector3d(yaw, 0.0, 0.0);
    s.v_WB = Eigen::Vector3d(std::cos(yaw) * v, std::sin(yaw) * v, 0.0);
    s.command = Eigen::Vector3d(command, 0.0, 0.0);
    s.friction_margin = 0.8;
    log.push_back(s);
  }
  return log;
}

TEST(RunMetricsTest, VelocityIsMeasuredInTheHeadingFrameAfterTheSettleTime) {
  // Heading 60°: world velocity (0.25, 0.43), heading-frame (0.5, 0).
  std::vector<RunSample> log = straightLine(5.0, 0.5, M_PI / 3.0, 0.5);
  // A transient in the first 1.5 s must not count.
  for (RunSample& s : log) {
    if (s.t < 1.5) s.v_WB *= 3.0;
  }
  const RunMetrics m = computeMetrics(log, 1.0);
  EXPECT_NEAR(m.mean_velocity.x(), 0.5, 1e-9);
  EXPECT_NEAR(m.mean_velocity.y(), 0.0, 1e-9);
  EXPECT_NEAR(m.velocity_tracking_rmse.x(), 0.0, 1e-9);
  EXPECT_NEAR(m.tracking_window_time, 3.5, 2e-3);
  EXPECT_NEAR(m.distance_travelled, 0.5 * 5.0, 1e-9);
  EXPECT_NEAR(m.max_horizontal_drift, 2.5, 1e-9);
  EXPECT_NEAR(m.sim_time, 5.0, 1e-12);
  EXPECT_NEAR(m.real_time_factor, 5.0, 1e-12);
  EXPECT_FALSE(m.fell);
}

TEST(RunMetricsTest, TrackingErrorIsTheRmsAgainstTheCommand) {
  std::vector<RunSample> log = straightLine(4.0, 0.4, 0.0, 0.5);
  // Alternate ±0.1 m/s of lateral velocity: RMS 0.1.
  for (std::size_t i = 0; i < log.size(); ++i) log[i].v_WB.y() = (i % 2 == 0) ? 0.1 : -0.1;
  const RunMetrics m = computeMetrics(log, 1.0);
  EXPECT_NEAR(m.velocity_tracking_rmse.x(), 0.1, 1e-9);
  EXPECT_NEAR(m.velocity_tracking_rmse.y(), 0.1, 1e-9);
  EXPECT_NEAR(m.mean_velocity.x(), 0.4, 1e-9);
}

TEST(RunMetricsTest, StandingHasNoTrackingWindow) {
  const RunMetrics m = computeMetrics(straightLine(3.0, 0.0, 0.0, 0.0), 1.0);
  EXPECT_TRUE(std::isnan(m.mean_velocity.x()));
  EXPECT_EQ(m.tracking_window_time, 0.0);
  EXPECT_NE(metricsToJson(m).find("\"mean_velocity\": [null, null, null]"), std::string::npos);
}

TEST(RunMetricsTest, FallsAreDetectedByEachCriterion) {
  const std::vector<RunSample> base = straightLine(2.0, 0.0, 0.0, 0.0);
  struct Case {
    int component;  // 0: height, 1: roll, 2: pitch, 3: body contact
    const char* word;
  };
  for (const Case c : {Case{0, "height"}, Case{1, "roll"}, Case{2, "pitch"}, Case{3, "contact"}}) {
    std::vector<RunSample> log = base;
    for (std::size_t i = 1200; i < log.size(); ++i) {
      if (c.component == 0) log[i].p_WB.z() = 0.30;
      if (c.component == 1) log[i].theta_WB(2) = -0.7;
      if (c.component == 2) log[i].theta_WB(1) = 0.65;
      if (c.component == 3) log[i].non_foot_contacts = 1;
    }
    const RunMetrics m = computeMetrics(log, 1.0);
    EXPECT_TRUE(m.fell) << c.word;
    EXPECT_NEAR(m.fall_time, 1.2, 1e-9) << c.word;
    EXPECT_NE(m.fall_reason.find(c.word), std::string::npos) << m.fall_reason;
  }
  EXPECT_TRUE(fallReason(base[0]).empty());
}

TEST(RunMetricsTest, AStepTheSimulatorRejectedIsAFall) {
  for (const bool unstable : {true, false}) {
    std::vector<RunSample> log = straightLine(2.0, 0.0, 0.0, 0.0);
    (unstable ? log[700].sim_unstable : log[700].non_finite_torque) = true;
    const RunMetrics m = computeMetrics(log, 1.0);
    EXPECT_TRUE(m.fell);
    EXPECT_NEAR(m.fall_time, 0.7, 1e-9);
    EXPECT_NE(m.fall_reason.find(unstable ? "simulation unstable" : "non-finite joint torque"),
              std::string::npos)
        << m.fall_reason;
  }
}

// A monitor that joins a running simulation: simulated time counts from its first sample.
TEST(RunMetricsTest, SimulatedTimeCountsFromTheStartTime) {
  std::vector<RunSample> log = straightLine(3.0, 0.0, 0.0, 0.0);
  log.erase(log.begin(), log.begin() + 290);  // first sample at 0.29 s
  EXPECT_NEAR(computeMetrics(log, 2.0).sim_time, 3.0, 1e-12);
  MetricsOptions options;
  options.start_time = log.front().t;
  const RunMetrics m = computeMetrics(log, 2.0, options);
  EXPECT_NEAR(m.sim_time, 2.71, 1e-12);
  EXPECT_NEAR(m.real_time_factor, 2.71 / 2.0, 1e-12);
  log[1000].p_WB.z() = 0.2;  // falls at t = 1.29 s, 1.0 s after the log starts
  EXPECT_NEAR(computeMetrics(log, 2.0, options).fall_time, 1.0, 1e-12);
}

TEST(RunMetricsTest, HeightAttitudeSolveTimesFrictionAndSaturation) {
  std::vector<RunSample> log = straightLine(1.0, 0.0, 0.0, 0.0);  // 1001 samples
  for (std::size_t i = 0; i < log.size(); ++i) {
    log[i].p_WB.z() = 0.5 + 0.1 * static_cast<double>(i) / 1000.0;
    log[i].theta_WB(2) = i == 10 ? -0.2 : 0.0;
    log[i].theta_WB(1) = i == 20 ? 0.3 : 0.0;
    if (i % 10 == 0) {
      log[i].mpc_updated = true;
      log[i].solve_ms = static_cast<double>(i / 10 + 1);  // 1 .. 101 ms
      log[i].sqp_failed = i == 500;
    }
    log[i].friction_margin = i == 700 ? 0.1 : 0.9;
    log[i].saturated_joints = i < 100 ? 12 : 0;
    log[i].wbc_safe_mode = i >= 200 && i < 203;
  }
  log[3].friction_margin = std::nan("");  // no foot in contact: ignored
  log[50].friction_margin = 0.0;          // inside the start-up time: ignored
  const RunMetrics m = computeMetrics(log, 2.0);
  EXPECT_NEAR(m.base_height.min, 0.5, 1e-12);
  EXPECT_NEAR(m.base_height.max, 0.6, 1e-12);
  EXPECT_NEAR(m.base_height.mean, 0.55, 1e-12);
  EXPECT_DOUBLE_EQ(m.max_abs_roll, 0.2);
  EXPECT_DOUBLE_EQ(m.max_abs_pitch, 0.3);
  EXPECT_EQ(m.mpc_updates, 101);
  EXPECT_EQ(m.sqp_failures, 1);
  EXPECT_DOUBLE_EQ(m.solve_p50, 51.0);
  EXPECT_DOUBLE_EQ(m.solve_p99, 100.0);
  EXPECT_DOUBLE_EQ(m.solve_max, 101.0);
  EXPECT_DOUBLE_EQ(m.min_friction_margin, 0.1);
  EXPECT_NEAR(m.torque_saturation_fraction, 100.0 / 1001.0, 1e-12);
  EXPECT_NEAR(m.wbc_safe_mode_fraction, 3.0 / 1001.0, 1e-12);
  const std::string json = metricsToJson(m);
  for (const char* key : {"fell", "fall_time", "sim_time", "wall_time", "real_time_factor",
                          "mean_velocity", "velocity_tracking_rmse", "base_height",
                          "max_abs_roll", "max_abs_pitch", "distance_travelled",
                          "mpc_solve_ms", "sqp_failures", "min_friction_margin",
                          "torque_saturation_fraction", "wbc_safe_mode_fraction"}) {
    EXPECT_NE(json.find(std::string("\"") + key + "\""), std::string::npos) << key;
  }
}

TEST(RunMetricsTest, EmptyLogIsAnError) {
  EXPECT_THROW(computeMetrics({}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
