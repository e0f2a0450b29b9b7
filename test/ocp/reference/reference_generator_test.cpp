#include "legged_nmpc/ocp/reference/reference_generator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace legged_nmpc {
namespace {

ReferenceGenerator makeGenerator() {
  Eigen::Matrix<double, kNumJoints, 1> q0;
  for (int j = 0; j < kNumJoints; ++j) q0(j) = 0.1 * (j + 1);
  return ReferenceGenerator(52.0, 0.575, q0, CommandLimits{});
}

StateVector stateAt(double x, double y, double yaw) {
  StateVector s = StateVector::Random();
  s(state_index::kBasePosition) = x;
  s(state_index::kBasePosition + 1) = y;
  s(state_index::kBaseOrientation) = yaw;
  return s;
}

TEST(ReferenceGenerator, StraightLineInTheHeadingFrame) {
  ReferenceGenerator gen = makeGenerator();
  const double yaw = 0.5;
  gen.reset(2.0, stateAt(1.0, -1.0, yaw), VelocityCommand{0.5, 0.2, 0.0});
  const StateVector s = gen.stateReference(2.8);
  const Eigen::Vector2d v_W(std::cos(yaw) * 0.5 - std::sin(yaw) * 0.2,
                            std::sin(yaw) * 0.5 + std::cos(yaw) * 0.2);
  EXPECT_NEAR(s(0), v_W.x(), 1e-12);
  EXPECT_NEAR(s(1), v_W.y(), 1e-12);
  EXPECT_EQ(s(2), 0.0);
  EXPECT_EQ(s.segment<3>(3).norm(), 0.0);
  EXPECT_NEAR(s(6), 1.0 + 0.8 * v_W.x(), 1e-12);
  EXPECT_NEAR(s(7), -1.0 + 0.8 * v_W.y(), 1e-12);
  EXPECT_DOUBLE_EQ(s(8), 0.575);
  EXPECT_DOUBLE_EQ(s(9), yaw);
  EXPECT_EQ(s(10), 0.0);
  EXPECT_EQ(s(11), 0.0);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_DOUBLE_EQ(s(12 + j), 0.1 * (j + 1));
}

TEST(ReferenceGenerator, TurningIntegratesTheRotatedVelocityExactly) {
  ReferenceGenerator gen = makeGenerator();
  const double yaw0 = 3.0;  // near pi: the yaw is not wrapped
  gen.reset(0.0, stateAt(0.3, 0.4, yaw0), VelocityCommand{0.6, -0.1, 0.8}, 0.05);
  // Fine midpoint-rule integration of the world velocity as the oracle.
  const double T = 1.0;
  const int n = 100000;
  double x = 0.3, y = 0.4;
  for (int i = 0; i < n; ++i) {
    const double psi = yaw0 + 0.8 * (i + 0.5) * T / n;
    x += T / n * (std::cos(psi) * 0.6 + std::sin(psi) * 0.1);
    y += T / n * (std::sin(psi) * 0.6 - std::cos(psi) * 0.1);
  }
  const StateVector s = gen.stateReference(T);
  EXPECT_NEAR(s(6), x, 1e-9);
  EXPECT_NEAR(s(7), y, 1e-9);
  EXPECT_NEAR(s(9), yaw0 + 0.8, 1e-15);
  EXPECT_GT(s(9), M_PI);  // unwrapped, continues past pi
  EXPECT_DOUBLE_EQ(s(8), 0.05 + 0.575);
  // v_com is the command rotated by the yaw at that time.
  EXPECT_NEAR(s(0), std::cos(yaw0 + 0.8) * 0.6 + std::sin(yaw0 + 0.8) * 0.1, 1e-12);
  // Consistency: the position reference's derivative is the velocity reference.
  const double h = 1e-5;
  const StateVector sp = gen.stateReference(0.4 + h), sm = gen.stateReference(0.4 - h);
  const StateVector s4 = gen.stateReference(0.4);
  EXPECT_NEAR((sp(6) - sm(6)) / (2 * h), s4(0), 1e-8);
  EXPECT_NEAR((sp(7) - sm(7)) / (2 * h), s4(1), 1e-8);
}

TEST(ReferenceGenerator, TinyYawRateIsContinuous) {
  ReferenceGenerator gen = makeGenerator();
  gen.reset(0.0, stateAt(0, 0, 0.2), VelocityCommand{0.5, 0.0, 1e-9});
  const StateVector a = gen.stateReference(0.7);
  gen.reset(0.0, stateAt(0, 0, 0.2), VelocityCommand{0.5, 0.0, 2e-6});
  const StateVector b = gen.stateReference(0.7);
  EXPECT_NEAR(a(6), b(6), 1e-6);
  EXPECT_NEAR(a(7), b(7), 1e-6);
}

TEST(ReferenceGenerator, CommandsAreClamped) {
  ReferenceGenerator gen = makeGenerator();
  gen.reset(0.0, stateAt(0, 0, 0), VelocityCommand{3.0, -2.0, 5.0});
  EXPECT_EQ(gen.command().forward, 1.0);
  EXPECT_EQ(gen.command().lateral, -0.5);
  EXPECT_EQ(gen.command().yaw_rate, 1.0);
}

TEST(ReferenceGenerator, InputReferenceSharesTheWeightAmongStanceFeet) {
  ReferenceGenerator gen = makeGenerator();
  const double mg = 52.0 * 9.81;
  const InputVector stance = gen.inputReference(ContactFlags::stance());
  const InputVector trot = gen.inputReference(ContactFlags::parse("LF_RH"));
  const InputVector walk = gen.inputReference(ContactFlags::parse("LF_RF_RH"));
  const InputVector fly = gen.inputReference(ContactFlags::fly());
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_DOUBLE_EQ(stance(3 * leg + 2), mg / 4);
    EXPECT_DOUBLE_EQ(trot(3 * leg + 2), (leg == 0 || leg == 3) ? mg / 2 : 0.0);
    EXPECT_DOUBLE_EQ(walk(3 * leg + 2), leg == 2 ? 0.0 : mg / 3);
    EXPECT_EQ(stance(3 * leg), 0.0);
    EXPECT_EQ(stance(3 * leg + 1), 0.0);
  }
  EXPECT_EQ(fly.norm(), 0.0);
  EXPECT_EQ(stance.tail<12>().norm(), 0.0);
  EXPECT_THROW(ReferenceGenerator(0.0, 0.5, Eigen::Matrix<double, 12, 1>::Zero(), {}),
               std::invalid_argument);
}

// A ramp of v_x, v_y and ω_z together (the full-speed reversal): the position reference is the
// integral of the ramped, rotated velocity, in each of the three pieces (both ramps running,
// only the linear one, none), checked against a fine midpoint rule that integrates the yaw
// rate and the velocity on its own.
TEST(ReferenceGenerator, ARampedCommandIntegratesTheRampedRotatedVelocity) {
  ReferenceGenerator gen = makeGenerator();
  const double t0 = 0.5, yaw0 = 3.0;
  const CommandRamp ramp{{1.0, 0.5, 1.0}, {-1.0, -0.5, -1.0}, {2.0, 3.0}};
  gen.reset(t0, stateAt(0.3, 0.4, yaw0), ramp, 0.05);
  ASSERT_NEAR(ramp.linearDuration(), 1.118, 1e-3);
  ASSERT_NEAR(ramp.yawDuration(), 2.0 / 3.0, 1e-12);
  // Oracle: ψ at the midpoints σ_k + h/2 by the midpoint rule on ω, p by the midpoint rule.
  const double h = 1e-5;
  const int n = 150000;  // 1.5 s
  double psi = yaw0 + 0.5 * h * ramp.at(0.25 * h).yaw_rate;
  double x = 0.3, y = 0.4;
  for (int k = 0; k < n; ++k) {
    const double mid = (k + 0.5) * h;
    if (k > 0) psi += h * ramp.at(k * h).yaw_rate;
    const VelocityCommand v = ramp.at(mid);
    x += h * (std::cos(psi) * v.forward - std::sin(psi) * v.lateral);
    y += h * (std::sin(psi) * v.forward + std::cos(psi) * v.lateral);
    if (k + 1 == 30000 || k + 1 == 90000 || k + 1 == n) {
      const double tau = (k + 1) * h;
      const StateVector s = gen.stateReference(t0 + tau);
      EXPECT_NEAR(s(6), x, 1e-9) << tau;
      EXPECT_NEAR(s(7), y, 1e-9) << tau;
      EXPECT_DOUBLE_EQ(s(8), 0.05 + 0.575);
    }
  }
  // The yaw: quadratic while ω ramps, then linear at the target rate.
  const double tw = ramp.yawDuration();
  EXPECT_NEAR(gen.stateReference(t0 + 0.3)(9), yaw0 + 0.3 + 0.5 * (-2.0 / tw) * 0.09, 1e-14);
  // ψ(T_ω) = ψ0 + (ω0 + ωt) T_ω / 2 = ψ0 for the reversal.
  EXPECT_NEAR(gen.stateReference(t0 + 1.5)(9), yaw0 - (1.5 - tw), 1e-14);
  for (double tau : {0.0, 0.3, 0.9, 1.5}) {
    const StateVector s = gen.stateReference(t0 + tau);
    // v_com = the ramped command rotated by the reference yaw; the command accessor agrees.
    const VelocityCommand v = ramp.at(tau);
    const double c = std::cos(s(9)), sn = std::sin(s(9));
    EXPECT_NEAR(s(0), c * v.forward - sn * v.lateral, 1e-14) << tau;
    EXPECT_NEAR(s(1), sn * v.forward + c * v.lateral, 1e-14) << tau;
    EXPECT_NEAR(gen.commandAt(t0 + tau).forward, v.forward, 1e-14);
    EXPECT_NEAR(gen.commandAt(t0 + tau).yaw_rate, v.yaw_rate, 1e-14);
    // The position reference's derivative is the velocity reference.
    const double e = 1e-5;
    const StateVector sp = gen.stateReference(t0 + tau + e), sm = gen.stateReference(t0 + tau - e);
    if (tau > 0.0) {
      EXPECT_NEAR((sp(6) - sm(6)) / (2 * e), s(0), 1e-8) << tau;
      EXPECT_NEAR((sp(7) - sm(7)) / (2 * e), s(1), 1e-8) << tau;
    }
  }
  // Continuous across the ends of the pieces.
  for (double tb : {tw, ramp.linearDuration()}) {
    const StateVector a = gen.stateReference(t0 + tb - 1e-12), b = gen.stateReference(t0 + tb);
    EXPECT_NEAR(a(6), b(6), 1e-11);
    EXPECT_NEAR(a(7), b(7), 1e-11);
    EXPECT_NEAR(a(9), b(9), 1e-11);
  }
  EXPECT_EQ(gen.stateReference(t0).segment<2>(6), Eigen::Vector2d(0.3, 0.4));
  EXPECT_EQ(gen.command().forward, -1.0);  // the target
  EXPECT_EQ(gen.ramp().start.forward, 1.0);
}

// A ramp that starts at its target is the constant command, bit for bit (before t0 as well).
TEST(ReferenceGenerator, ARampAtItsTargetIsTheConstantCommand) {
  ReferenceGenerator constant = makeGenerator(), ramped = makeGenerator();
  const VelocityCommand c{0.6, -0.1, 0.8};
  constant.reset(1.0, stateAt(0.3, 0.4, 0.2), c);
  ramped.reset(1.0, stateAt(0.3, 0.4, 0.2), CommandRamp{c, c, {2.0, 3.0}});
  for (double t : {0.9, 1.0, 1.37, 2.0}) {
    EXPECT_EQ(constant.stateReference(t), ramped.stateReference(t)) << t;
  }
}

// Only the linear part ramps (the yaw rate is at its target): a single ramp piece, then the
// closed form; clamping applies to both ends of the ramp.
TEST(ReferenceGenerator, ALinearRampAloneAndClampedEnds) {
  ReferenceGenerator gen = makeGenerator();
  gen.reset(0.0, stateAt(0.0, 0.0, 0.0),
            CommandRamp{{0.0, 0.0, 0.0}, {3.0, 0.0, 0.0}, {2.0, 3.0}});
  EXPECT_EQ(gen.command().forward, 1.0);  // clamped target: 0.5 s of ramp
  // x = a τ² / 2 during the ramp, then 0.25 + (τ − 0.5).
  EXPECT_NEAR(gen.stateReference(0.3)(6), 0.09, 1e-14);
  EXPECT_NEAR(gen.stateReference(0.3)(0), 0.6, 1e-14);
  EXPECT_NEAR(gen.stateReference(0.9)(6), 0.25 + 0.4, 1e-14);
  EXPECT_EQ(gen.stateReference(0.9)(0), 1.0);
  EXPECT_EQ(gen.stateReference(0.9)(7), 0.0);
  gen.reset(0.0, stateAt(0.0, 0.0, 0.0),
            CommandRamp{{-5.0, 2.0, 9.0}, {0.0, 0.0, 0.0}, {1.0, 1.0}});
  EXPECT_EQ(gen.ramp().start.forward, -1.0);
  EXPECT_EQ(gen.ramp().start.lateral, 0.5);
  EXPECT_EQ(gen.ramp().start.yaw_rate, 1.0);
}

TEST(ReferenceGenerator, RampAccelerationsMustBePositive) {
  ReferenceGenerator gen = makeGenerator();
  const StateVector s = stateAt(0.0, 0.0, 0.0);
  for (const CommandAcceleration& a :
       {CommandAcceleration{0.0, 1.0}, CommandAcceleration{1.0, -1.0},
        CommandAcceleration{std::nan(""), 1.0}}) {
    EXPECT_THROW(gen.reset(0.0, s, CommandRamp{{}, {1.0, 0.0, 0.0}, a}), std::invalid_argument);
  }
  EXPECT_NO_THROW(gen.reset(0.0, s, CommandRamp{{}, {1.0, 0.0, 0.0}, CommandAcceleration{}}));
  EXPECT_EQ(gen.stateReference(0.0)(0), 1.0);  // +inf: a step
}

}  // namespace
}  // namespace legged_nmpc
