/// Tests of the warm-start shift (warm_start.h) on a small hand-made policy.

#include "legged_nmpc/mpc/warm_start.h"

#include <gtest/gtest.h>

#include <vector>

namespace legged_nmpc {
namespace {

constexpr double kMass = 50.0;
constexpr double kG = 9.81;

// 4 intervals of 0.1 s; the base moves along x at 0.5 m/s (state = "time-like" ramp), trot
// LF_RH on [0, 0.2), RF_LH on [0.2, 0.4). Inputs carry distinct numbers per interval.
Policy toyPolicy() {
  Policy p(4);
  const ContactFlags lf_rh = ContactFlags::parse("LF_RH");
  const ContactFlags rf_lh = ContactFlags::parse("RF_LH");
  for (int k = 0; k <= 4; ++k) {
    p.times[k] = 0.1 * k;
    p.states[k].setZero();
    p.states[k](state_index::kComVelocity) = 0.5;
    p.states[k](state_index::kBasePosition) = 0.05 * k;
    p.states[k](state_index::kJointPositions) = static_cast<double>(k);
  }
  for (int k = 0; k < 4; ++k) {
    p.contacts[k] = k < 2 ? lf_rh : rf_lh;
    p.inputs[k] = InputVector::Constant(static_cast<double>(k + 1));
  }
  p.valid = true;
  return p;
}

TEST(WarmStartTest, InterpolatesStatesInsideTheOldWindowAndExtrapolatesTheTail) {
  const Policy p = toyPolicy();
  const std::vector<double> times = {0.05, 0.15, 0.25, 0.35, 0.45};
  std::vector<ContactFlags> contacts(4, ContactFlags::parse("LF_RH"));
  contacts[2] = contacts[3] = ContactFlags::parse("RF_LH");
  std::vector<Eigen::VectorXd> x, u;
  shiftGuess(p, times, contacts, kMass, kG, &x, &u);
  ASSERT_EQ(x.size(), 5u);
  ASSERT_EQ(u.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(x[k](state_index::kBasePosition), 0.5 * times[k], 1e-12) << k;
    EXPECT_NEAR(x[k](state_index::kJointPositions), times[k] / 0.1, 1e-12) << k;
  }
  // Tail node 0.05 s beyond t_N = 0.4: x_N moved on at its CoM velocity.
  EXPECT_NEAR(x[4](state_index::kBasePosition), 0.2 + 0.5 * 0.05, 1e-12);
  EXPECT_NEAR(x[4](state_index::kJointPositions), 4.0, 1e-12);
}

TEST(WarmStartTest, KeepsInputsOfTheSamePhaseAndRefillsChangedPhases) {
  const Policy p = toyPolicy();
  // Midpoints 0.09, 0.21, 0.31, 0.51 (old intervals 0, 2, 3 and beyond the window; kept off
  // the old nodes so that no rounding decides the interval).
  const std::vector<double> times = {0.02, 0.16, 0.26, 0.36, 0.66};
  std::vector<ContactFlags> contacts = {ContactFlags::parse("LF_RH"),
                                        ContactFlags::stance(),  // differs from RF_LH at 0.2
                                        ContactFlags::parse("RF_LH"),
                                        ContactFlags::parse("LF_RH")};
  std::vector<Eigen::VectorXd> x, u;
  shiftGuess(p, times, contacts, kMass, kG, &x, &u);
  // Interval 0: midpoint 0.09 lies in old interval 0 (LF_RH): copied.
  EXPECT_TRUE(u[0].isApprox(InputVector::Constant(1.0)));
  // Interval 2: midpoint 0.31 in old interval 3 (RF_LH): copied.
  EXPECT_TRUE(u[2].isApprox(InputVector::Constant(4.0)));
  // Interval 1: STANCE where the old plan had RF_LH (old interval 2): m g / 4 on every z, zero x/y; joint
  // velocities of RF and LH (stance in both) kept, of LF and RH (swing → stance) zeroed.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const int f = input_index::contactForce(leg);
    EXPECT_DOUBLE_EQ(u[1](f), 0.0);
    EXPECT_DOUBLE_EQ(u[1](f + 1), 0.0);
    EXPECT_DOUBLE_EQ(u[1](f + 2), kMass * kG / 4.0);
    const bool kept = leg == 1 || leg == 2;
    EXPECT_DOUBLE_EQ(u[1](input_index::jointVelocities(leg)), kept ? 3.0 : 0.0) << leg;
  }
  // Interval 3: beyond the old window: forces of LF_RH (m g / 2 on LF and RH, 0 on swing).
  EXPECT_DOUBLE_EQ(u[3](input_index::contactForce(0) + 2), kMass * kG / 2.0);
  EXPECT_DOUBLE_EQ(u[3](input_index::contactForce(1) + 2), 0.0);
  EXPECT_DOUBLE_EQ(u[3](input_index::contactForce(2) + 2), 0.0);
  EXPECT_DOUBLE_EQ(u[3](input_index::contactForce(3) + 2), kMass * kG / 2.0);
}

TEST(WarmStartTest, FlightPhaseGetsZeroForces) {
  InputVector u;
  gravityCompensatingInput(ContactFlags::fly(), kMass, kG, &u);
  EXPECT_TRUE(u.isZero());
  gravityCompensatingInput(ContactFlags::stance(), kMass, kG, &u);
  EXPECT_NEAR(u(2) + u(5) + u(8) + u(11), kMass * kG, 1e-9);
}

TEST(WarmStartTest, RejectsInconsistentSizesAndInvalidPolicies) {
  const Policy p = toyPolicy();
  std::vector<Eigen::VectorXd> x, u;
  std::vector<ContactFlags> contacts(4, ContactFlags::stance());
  EXPECT_THROW(shiftGuess(p, {0.0, 0.1}, contacts, kMass, kG, &x, &u), std::invalid_argument);
  Policy invalid = p;
  invalid.valid = false;
  EXPECT_THROW(shiftGuess(invalid, {0.0, 0.1, 0.2, 0.3, 0.4}, contacts, kMass, kG, &x, &u),
               std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
