#include "legged_nmpc/ocp/reference/swing_trajectory_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "allocation_counter.h"
#include "legged_nmpc/common/config.h"
#include "legged_nmpc/ocp/gait/gait_schedule.h"

namespace legged_nmpc {
namespace {

using testing::AllocationCounter;
constexpr int kLF = 0, kRF = 1, kLH = 2, kRH = 3;

const GaitLibrary& library() {
  static const GaitLibrary lib =
      loadGaitLibrary(std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/gaits.yaml");
  return lib;
}

// Central difference of z, relative error vs ż (absolute near zero).
void expectVelocityIsDerivative(const SwingTrajectoryPlanner& planner, int leg, double t) {
  const double h = 1e-6;
  const double fd = (planner.zReference(leg, t + h) - planner.zReference(leg, t - h)) / (2 * h);
  const double v = planner.zVelocityReference(leg, t);
  EXPECT_LE(std::abs(fd - v), 1e-6 * std::max(1.0, std::abs(v))) << "leg " << leg << " t " << t;
}

TEST(SwingTrajectoryPlanner, DefaultsAreTheReferenceValues) {
  const SwingTrajectorySettings s;
  EXPECT_EQ(s.liftoff_velocity, 0.2);
  EXPECT_EQ(s.touchdown_velocity, -0.4);
  EXPECT_EQ(s.swing_height, 0.1);
  EXPECT_EQ(s.swing_time_scale, 0.15);
  EXPECT_EQ(s.touchdown_after_horizon, 0.2);
  EXPECT_EQ(s.position_error_gain, 0.0);  // the toolbox's ANYmal default: no position feedback
}

TEST(SwingTrajectoryPlanner, TrotSwingHitsItsBoundaryConditions) {
  const GaitSchedule gait(library(), "trot", 0.0);
  const ModeSchedule modes = gait.modeSchedule(0.0, 1.0);
  SwingTrajectoryPlanner planner;
  const std::array<double, 4> liftoff = {0.02, 0.03, 0.01, 0.0};  // foot heights (m)
  const std::array<double, 4> ground = {0.0, 0.0, 0.0, 0.0};
  planner.update(modes, 0.0, 1.0, liftoff, ground);

  // RF swings first, on [0, 0.35].
  const SwingPhase* rf = planner.swingAt(kRF, 0.1);
  ASSERT_NE(rf, nullptr);
  EXPECT_DOUBLE_EQ(rf->liftoff_time, 0.0);
  EXPECT_NEAR(rf->touchdown_time, 0.35, 1e-12);
  EXPECT_NEAR(rf->apex_time, 0.175, 1e-12);
  EXPECT_NEAR(planner.apexTime(kRF, 0.1), 0.175, 1e-12);
  EXPECT_DOUBLE_EQ(rf->scaling, 1.0);
  EXPECT_NEAR(planner.zReference(kRF, 0.0), 0.03, 1e-12);           // z(lift-off)
  EXPECT_NEAR(planner.zVelocityReference(kRF, 0.0), 0.2, 1e-12);    // ż(lift-off)
  EXPECT_NEAR(planner.zReference(kRF, 0.175), 0.13, 1e-12);         // apex = z_lo + 0.1
  EXPECT_NEAR(planner.zVelocityReference(kRF, 0.175), 0.0, 1e-12);  // the apex is a maximum
  EXPECT_NEAR(planner.zReference(kRF, 0.35), 0.0, 1e-12);           // lands on the ground
  EXPECT_NEAR(planner.zVelocityReference(kRF, 0.35), -0.4, 1e-12);  // ż(touchdown)

  // The second RF swing [0.7, 1.05] lifts off from the ground it landed on.
  const SwingPhase* rf2 = planner.swingAt(kRF, 0.8);
  ASSERT_NE(rf2, nullptr);
  EXPECT_NEAR(rf2->liftoff_time, 0.7, 1e-12);
  EXPECT_NEAR(planner.zReference(kRF, rf2->liftoff_time), 0.0, 1e-12);
  EXPECT_NEAR(planner.zReference(kRF, rf2->apex_time), 0.1, 1e-12);
  EXPECT_EQ(planner.swings(kRF).size(), 2u);
  EXPECT_EQ(planner.swings(kLF).size(), 1u);  // [0.35, 0.7]; the next one starts at 1.05

  // The swing in progress at t1 = 1.0 ends at its scheduled touchdown 1.05.
  EXPECT_NEAR(rf2->touchdown_time, 1.05, 1e-12);
  EXPECT_TRUE(rf2->touchdown_scheduled);

  // Stance: height of the contact, zero velocity.
  EXPECT_EQ(planner.swingAt(kLF, 0.1), nullptr);
  EXPECT_NEAR(planner.zReference(kLF, 0.1), 0.02, 1e-12);  // before its first swing
  EXPECT_EQ(planner.zVelocityReference(kLF, 0.1), 0.0);
  EXPECT_NEAR(planner.zReference(kRF, 0.5), 0.0, 1e-12);   // after landing
  EXPECT_EQ(planner.zVelocityReference(kRF, 0.5), 0.0);
  EXPECT_TRUE(std::isnan(planner.apexTime(kLF, 0.1)));
}

TEST(SwingTrajectoryPlanner, VelocityIsTheDerivativeAndC1AtTheApex) {
  const GaitSchedule gait(library(), "trot", 0.0);
  SwingTrajectoryPlanner planner;
  planner.update(gait.modeSchedule(0.0, 1.0), 0.0, 1.0, {0.02, 0.03, 0.01, 0.0});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> time(0.0, 1.0);
  for (int i = 0; i < 400; ++i) {
    const int leg = i % 4;
    const double t = time(rng);
    bool near_knot = false;  // the acceleration jumps at lift-off, apex and touchdown
    for (const SwingPhase& swing : planner.swings(leg)) {
      for (const double knot : {swing.liftoff_time, swing.apex_time, swing.touchdown_time}) {
        near_knot |= std::abs(t - knot) < 1e-5;
      }
    }
    if (!near_knot) expectVelocityIsDerivative(planner, leg, t);
  }

  // C⁰ and C¹ at the apex: both one-sided limits agree.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (const SwingPhase& swing : planner.swings(leg)) {
      const double ta = swing.apex_time;
      const double h = 1e-7;
      EXPECT_NEAR(swing.height(ta - h), swing.height(ta + h), 1e-9);
      EXPECT_NEAR(swing.velocity(ta - h), swing.velocity(ta + h), 1e-5);
      EXPECT_NEAR(swing.velocity(ta), 0.0, 1e-12);
      // (ż is not differentiated across the apex: z is C¹ there, its acceleration jumps.)
      // The apex is the highest point of a swing that lands where it lifted off.
      if (swing.liftoff_height == swing.touchdown_height) {
        for (double t = swing.liftoff_time; t <= swing.touchdown_time; t += 0.005) {
          EXPECT_LE(swing.height(t), swing.apex_height + 1e-12);
        }
      }
    }
  }
}

TEST(SwingTrajectoryPlanner, ShortSwingsAreScaledDown) {
  // skipping: LF_RH [0, 0.27), FLY [0.27, 0.30), LF_RH [0.30, 0.57), FLY, RF_LH [0.60, 0.87),
  // FLY, RF_LH [0.90, 1.17), FLY [1.17, 1.20): LF swings for 30 ms at 0.27 and 0.63 s at 0.57.
  const GaitSchedule gait(library(), "skipping", 0.0);
  SwingTrajectoryPlanner planner;
  planner.update(gait.modeSchedule(0.0, 1.0), 0.0, 1.0, {0.0, 0.0, 0.0, 0.0});
  // LF: LF_RH [0, 0.27), FLY [0.27, 0.30) → a 30 ms swing [0.27, 0.30].
  const SwingPhase* lf = planner.swingAt(kLF, 0.28);
  ASSERT_NE(lf, nullptr);
  EXPECT_NEAR(lf->touchdown_time - lf->liftoff_time, 0.03, 1e-12);
  const double s = 0.03 / 0.15;
  EXPECT_NEAR(lf->scaling, s, 1e-12);
  EXPECT_NEAR(planner.zVelocityReference(kLF, lf->liftoff_time), s * 0.2, 1e-12);
  EXPECT_NEAR(planner.zVelocityReference(kLF, lf->touchdown_time), s * -0.4, 1e-12);
  EXPECT_NEAR(planner.zReference(kLF, lf->apex_time), s * 0.1, 1e-12);
  // Inside both cubic segments (the FD stencil must not cross lift-off, apex or touchdown,
  // where the acceleration jumps).
  for (int i = 1; i < 30; ++i) {
    const double t = lf->liftoff_time + 0.001 * i;
    if (std::abs(t - lf->apex_time) > 1e-5) expectVelocityIsDerivative(planner, kLF, t);
  }
  // A long swing of the same gait is not scaled.
  const SwingPhase* lf_long = planner.swingAt(kLF, 0.7);
  ASSERT_NE(lf_long, nullptr);
  EXPECT_NEAR(lf_long->touchdown_time - lf_long->liftoff_time, 0.63, 1e-12);
  EXPECT_EQ(lf_long->scaling, 1.0);
}

TEST(SwingTrajectoryPlanner, SwingInProgressAtT0StartsAtItsScheduledLiftoff) {
  const GaitSchedule gait(library(), "trot", 0.0);
  SwingTrajectoryPlanner planner;
  // t0 = 0.5: LF and RH swing since 0.35 and lifted off at 0.04 m.
  planner.update(gait.modeSchedule(0.5, 1.5), 0.5, 1.5, {0.04, 0.0, 0.0, 0.04},
                 {0.0, 0.0, 0.0, 0.0});
  const SwingPhase* lf = planner.swingAt(kLF, 0.5);
  ASSERT_NE(lf, nullptr);
  EXPECT_NEAR(lf->liftoff_time, 0.35, 1e-12);
  EXPECT_TRUE(lf->liftoff_scheduled);
  EXPECT_NEAR(lf->apex_height, 0.14, 1e-12);
  EXPECT_NEAR(planner.zReference(kLF, 0.7), 0.0, 1e-12);
}

TEST(SwingTrajectoryPlanner, OpenEndedSwingsLandTouchdownAfterHorizonPastT1) {
  // A hand-made schedule: LF in swing from 0.2 on, forever; RF in swing before the schedule.
  const ContactFlags lf_up = ContactFlags::parse("RF_LH_RH");
  const ContactFlags rf_up = ContactFlags::parse("LF_LH_RH");
  const ModeSchedule modes({0.2, 0.4}, {rf_up, ContactFlags::stance(), lf_up});
  SwingTrajectoryPlanner planner;
  planner.update(modes, 0.0, 1.0, {0.0, 0.05, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0});
  const SwingPhase* lf = planner.swingAt(kLF, 0.9);
  ASSERT_NE(lf, nullptr);
  EXPECT_NEAR(lf->liftoff_time, 0.4, 1e-12);
  EXPECT_FALSE(lf->touchdown_scheduled);
  EXPECT_NEAR(lf->touchdown_time, 1.0 + 0.2, 1e-12);
  const SwingPhase* rf = planner.swingAt(kRF, 0.1);
  ASSERT_NE(rf, nullptr);
  EXPECT_FALSE(rf->liftoff_scheduled);
  EXPECT_DOUBLE_EQ(rf->liftoff_time, 0.0);  // planned from t0 at the given height
  EXPECT_NEAR(planner.zReference(kRF, 0.0), 0.05, 1e-12);
  EXPECT_NEAR(rf->touchdown_time, 0.2, 1e-12);
  EXPECT_NEAR(rf->scaling, 0.2 / 0.15 > 1 ? 1.0 : 0.2 / 0.15, 1e-12);
}

TEST(SwingTrajectoryPlanner, UpdateAndQueriesAllocateNothing) {
  GaitSchedule gait(library(), "stance", 0.0);
  gait.requestGait("trot", 0.0);
  ModeSchedule modes;
  SwingTrajectoryPlanner planner;
  gait.modeSchedule(0.0, 1.0, &modes);
  AllocationCounter counter;
  double sum = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double t0 = 0.01 * k;
    gait.modeSchedule(t0, t0 + 1.0, &modes);
    planner.update(modes, t0, t0 + 1.0, {0.0, 0.0, 0.0, 0.0});
    for (int i = 0; i < 67; ++i) {
      sum += planner.zVelocityReference(i % 4, t0 + 0.015 * i);
      sum += planner.zReference(i % 4, t0 + 0.015 * i);
    }
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(SwingTrajectoryPlanner, SettingsLoadStrictly) {
  const ConfigNode good = ConfigNode::loadString(R"(
swing:
  liftoff_velocity: 0.3
  touchdown_velocity: -0.5
  swing_height: 0.12
  swing_time_scale: 0.2
  touchdown_after_horizon: 0.25
  position_error_gain: 15.0
)", "task.yaml");
  const SwingTrajectorySettings s = loadSwingTrajectorySettings(good.child("swing"));
  EXPECT_EQ(s.liftoff_velocity, 0.3);
  EXPECT_EQ(s.touchdown_velocity, -0.5);
  EXPECT_EQ(s.swing_height, 0.12);
  EXPECT_EQ(s.swing_time_scale, 0.2);
  EXPECT_EQ(s.touchdown_after_horizon, 0.25);
  EXPECT_EQ(s.position_error_gain, 15.0);

  const auto error = [](const std::string& text) -> std::string {
    try {
      loadSwingTrajectorySettings(ConfigNode::loadString(text, "task.yaml").child("swing"));
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  std::string msg = error(
      "swing: {liftoff_velocity: 0.3, touchdown_velocity: -0.5, swing_height: 0.12, "
      "swing_time_scale: 0.2, position_error_gain: 0.0}");
  EXPECT_NE(msg.find("task.yaml: key 'swing.touchdown_after_horizon': missing"), std::string::npos)
      << msg;
  msg = error(
      "swing: {liftoff_velocity: 0.3, touchdown_velocity: -0.5, swing_height: 0.12, "
      "swing_time_scale: 0.2, touchdown_after_horizon: 0.2}");
  EXPECT_NE(msg.find("task.yaml: key 'swing.position_error_gain': missing"), std::string::npos)
      << msg;
  msg = error(
      "swing: {liftoff_velocity: 0.3, touchdown_velocity: -0.5, swing_height: 0.12, "
      "swing_time_scale: 0.2, touchdown_after_horizon: 0.2, position_error_gain: -1.0}");
  EXPECT_NE(msg.find("task.yaml: key 'swing.position_error_gain': must be a finite number >= 0"),
            std::string::npos)
      << msg;
  msg = error(
      "swing: {liftoff_velocity: 0.3, touchdown_velocity: -0.5, swing_height: 0.12, "
      "swing_time_scale: 0.2, touchdown_after_horizon: 0.2, position_error_gain: .inf}");
  EXPECT_NE(msg.find("task.yaml: key 'swing.position_error_gain'"), std::string::npos) << msg;
  msg = error(
      "swing: {liftoff_velocity: 0.3, touchdown_velocity: -0.5, swing_height: 0.12, "
      "swing_time_scale: 0.2, touchdown_after_horizon: 0.2, position_error_gain: 0.0, apex: 1}");
  EXPECT_NE(msg.find("key 'swing.apex': unknown key"), std::string::npos) << msg;
  msg = error(
      "swing: {liftoff_velocity: 0.3, touchdown_velocity: -0.5, swing_height: 0.12, "
      "swing_time_scale: 0.0, touchdown_after_horizon: 0.2, position_error_gain: 0.0}");
  EXPECT_NE(msg.find("key 'swing.swing_time_scale': must be > 0"), std::string::npos) << msg;
  msg = error(
      "swing: {liftoff_velocity: fast, touchdown_velocity: -0.5, swing_height: 0.12, "
      "swing_time_scale: 0.1, touchdown_after_horizon: 0.2, position_error_gain: 0.0}");
  EXPECT_NE(msg.find("key 'swing.liftoff_velocity'"), std::string::npos) << msg;
  EXPECT_THROW(SwingTrajectoryPlanner(SwingTrajectorySettings{0.2, -0.4, 0.1, 0.0, 0.2}),
               std::invalid_argument);
  EXPECT_THROW(SwingTrajectoryPlanner(SwingTrajectorySettings{0.2, -0.4, 0.1, 0.15, 0.2, -2.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
