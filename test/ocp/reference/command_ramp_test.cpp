/// Tests of the acceleration-limited command ramp (command_ramp.h).

#include "legged_nmpc/ocp/reference/command_ramp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace legged_nmpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double linearDistance(const VelocityCommand& a, const VelocityCommand& b) {
  return std::hypot(a.forward - b.forward, a.lateral - b.lateral);
}

// Each step moves (v_x, v_y) by exactly a_lin·dt along the straight line to the target and ω_z
// by exactly a_yaw·dt, or by what is left if that is less, landing exactly on the target.
TEST(CommandRamp, StepsMoveByTheAccelerationTimesDtAndLandExactlyOnTheTarget) {
  const CommandAcceleration a{2.0, 3.0};
  const VelocityCommand target{0.6, 0.8, -1.2};  // |Δv| = 1 (0.5 s), |Δω| = 1.2 (0.4 s)
  const double dt = 0.01;
  VelocityCommand c;
  for (int k = 1; k <= 60; ++k) {
    const double left_linear = linearDistance(c, target);
    const double left_yaw = std::abs(target.yaw_rate - c.yaw_rate);
    const VelocityCommand next = rampToward(c, target, a, dt);
    EXPECT_NEAR(linearDistance(next, c), std::min(a.linear * dt, left_linear), 1e-12) << k;
    EXPECT_NEAR(std::abs(next.yaw_rate - c.yaw_rate), std::min(a.yaw * dt, left_yaw), 1e-12)
        << k;
    // On the line from the start (the origin) to the target.
    EXPECT_NEAR(next.forward * target.lateral - next.lateral * target.forward, 0.0, 1e-15);
    if (left_linear < a.linear * dt * (1 - 1e-9)) {
      EXPECT_EQ(next.forward, target.forward) << k;
      EXPECT_EQ(next.lateral, target.lateral) << k;
    }
    if (left_yaw < a.yaw * dt * (1 - 1e-9)) {
      EXPECT_EQ(next.yaw_rate, target.yaw_rate) << k;
    }
    c = next;
    // The yaw rate is limited on its own: it is there after 0.4 s, the linear part after 0.5 s
    // (up to one step of rounding).
    if (k == 39) {
      EXPECT_GT(std::abs(c.yaw_rate - target.yaw_rate), 0.029);
    } else if (k == 41) {
      EXPECT_EQ(c.yaw_rate, target.yaw_rate);
    } else if (k == 49) {
      EXPECT_GT(linearDistance(c, target), 0.019);
    } else if (k == 51) {
      EXPECT_EQ(c.forward, target.forward);
    }
  }
  EXPECT_EQ(c.forward, target.forward);
  EXPECT_EQ(c.lateral, target.lateral);
  EXPECT_EQ(c.yaw_rate, target.yaw_rate);
}

TEST(CommandRamp, ALastStepShorterThanTheLimitLandsOnTheTarget) {
  const CommandAcceleration a{2.0, 2.0};
  const VelocityCommand c = rampToward({0.99, 0.0, 0.995}, {1.0, 0.0, 1.0}, a, 0.01);
  EXPECT_EQ(c.forward, 1.0);
  EXPECT_EQ(c.yaw_rate, 1.0);
}

TEST(CommandRamp, AtFollowsTheRampAndItsDurations) {
  const CommandRamp ramp{{1.0, 0.5, 1.0}, {-1.0, -0.5, -1.0}, {2.0, 4.0}};
  EXPECT_NEAR(ramp.linearDuration(), std::hypot(2.0, 1.0) / 2.0, 1e-15);
  EXPECT_DOUBLE_EQ(ramp.yawDuration(), 0.5);
  EXPECT_FALSE(ramp.isConstant());
  // The start before and at 0, halfway, the target from each duration on.
  for (double tau : {-1.0, 0.0}) {
    EXPECT_EQ(ramp.at(tau).forward, 1.0);
    EXPECT_EQ(ramp.at(tau).yaw_rate, 1.0);
  }
  const VelocityCommand half = ramp.at(0.5 * ramp.linearDuration());
  EXPECT_NEAR(half.forward, 0.0, 1e-15);
  EXPECT_NEAR(half.lateral, 0.0, 1e-15);
  EXPECT_NEAR(ramp.at(0.25).yaw_rate, 0.0, 1e-15);
  EXPECT_EQ(ramp.at(0.5).yaw_rate, -1.0);
  EXPECT_EQ(ramp.at(ramp.linearDuration()).forward, -1.0);
  EXPECT_EQ(ramp.at(ramp.linearDuration()).lateral, -0.5);
  // at(τ) is one step of τ: the tracked command of an MPC that updates at τ.
  const VelocityCommand step = rampToward(ramp.start, ramp.target, ramp.acceleration, 0.3);
  EXPECT_EQ(step.forward, ramp.at(0.3).forward);
  EXPECT_EQ(step.yaw_rate, ramp.at(0.3).yaw_rate);
}

TEST(CommandRamp, InfiniteAccelerationIsAStepAndEqualCommandsAreConstant) {
  const CommandRamp step{{1.0, 0.0, 1.0}, {-1.0, 0.2, -1.0}, {kInf, kInf}};
  EXPECT_EQ(step.linearDuration(), 0.0);
  EXPECT_EQ(step.yawDuration(), 0.0);
  EXPECT_TRUE(step.isConstant());
  EXPECT_EQ(step.at(0.0).forward, -1.0);
  EXPECT_EQ(step.at(0.0).lateral, 0.2);
  EXPECT_EQ(step.at(0.0).yaw_rate, -1.0);
  EXPECT_EQ(step.at(-0.1).forward, 1.0);  // before τ = 0: the start
  const CommandRamp same = CommandRamp::constant({0.3, -0.1, 0.2});
  EXPECT_TRUE(same.isConstant());
  EXPECT_EQ(same.at(0.7).forward, 0.3);
  // Limited but already there: constant too.
  EXPECT_TRUE((CommandRamp{{0.3, 0.0, 0.1}, {0.3, 0.0, 0.1}, {1.0, 1.0}}.isConstant()));
}

}  // namespace
}  // namespace legged_nmpc
