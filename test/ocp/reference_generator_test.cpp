#include "legged_nmpc/ocp/reference_generator.h"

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

}  // namespace
}  // namespace legged_nmpc
