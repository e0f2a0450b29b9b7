#include "legged_nmpc/mpc/policy.h"

#include <gtest/gtest.h>

#include "allocation_counter.h"

namespace legged_nmpc {
namespace {

Policy makePolicy() {
  Policy p(3);
  p.times = {1.0, 1.1, 1.25, 1.3};
  for (int k = 0; k <= 3; ++k) p.states[k].setConstant(static_cast<double>(k));
  for (int k = 0; k < 3; ++k) {
    p.inputs[k].setConstant(10.0 * (k + 1));
    p.gains[k].setConstant(-static_cast<double>(k));
  }
  p.contacts = {ContactFlags::stance(), ContactFlags::parse("LF_RH"), ContactFlags::fly()};
  p.valid = true;
  return p;
}

TEST(Policy, InterpolatesStatesAndHoldsInputsPerInterval) {
  const Policy p = makePolicy();
  PolicySample s;
  p.evaluate(1.05, &s);
  EXPECT_EQ(s.interval, 0);
  EXPECT_NEAR(s.x(0), 0.5, 1e-12);
  EXPECT_EQ(s.u(0), 10.0);
  EXPECT_EQ((*s.K)(0, 0), 0.0);
  EXPECT_EQ(s.contacts, ContactFlags::stance());
  EXPECT_FALSE(s.clamped);
  p.evaluate(1.2, &s);  // 1/3 into [1.1, 1.25)
  EXPECT_EQ(s.interval, 1);
  EXPECT_NEAR(s.x(5), 1.0 + 2.0 / 3.0, 1e-12);
  EXPECT_EQ(s.u(3), 20.0);
  EXPECT_EQ((*s.K)(2, 2), -1.0);
  EXPECT_EQ(s.contacts, ContactFlags::parse("LF_RH"));
  p.evaluate(1.1, &s);  // a node belongs to the interval it starts
  EXPECT_EQ(s.interval, 1);
  EXPECT_NEAR(s.x(0), 1.0, 1e-12);
}

TEST(Policy, ClampsOutsideItsWindowAndSaysSo) {
  const Policy p = makePolicy();
  PolicySample s;
  p.evaluate(0.5, &s);
  EXPECT_TRUE(s.clamped);
  EXPECT_EQ(s.interval, 0);
  EXPECT_NEAR(s.x(0), 0.0, 1e-12);
  p.evaluate(2.0, &s);
  EXPECT_TRUE(s.clamped);
  EXPECT_EQ(s.interval, 2);
  EXPECT_NEAR(s.x(0), 3.0, 1e-12);
  EXPECT_EQ(s.contacts, ContactFlags::fly());
}

TEST(Policy, EvaluationAllocatesNothing) {
  const Policy p = makePolicy();
  PolicySample s;
  testing::AllocationCounter counter;
  for (double t = 0.9; t < 1.4; t += 0.01) p.evaluate(t, &s);
  EXPECT_EQ(counter.count(), 0);
}

TEST(Policy, RejectsAnEmptyHorizon) {
  EXPECT_THROW(Policy(0), std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
