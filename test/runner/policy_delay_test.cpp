/// Tests of the latency model (policy_delay.h).

#include "legged_nmpc/runner/policy_delay.h"

#include <gtest/gtest.h>

namespace legged_nmpc {
namespace {

Policy stamped(double t0) {
  Policy p(3);
  for (int k = 0; k <= 3; ++k) p.times[k] = t0 + 0.1 * k;
  p.valid = true;
  return p;
}

TEST(PolicyDelayTest, APolicyBecomesActiveAfterItsDelay) {
  PolicyDelay d(3);
  EXPECT_FALSE(d.active().valid);
  d.submit(stamped(0.0), 0, 0);  // the start-up solve: at once
  EXPECT_TRUE(d.active().valid);
  d.submit(stamped(0.01), 10, 10);
  for (long step = 11; step < 20; ++step) {
    EXPECT_FALSE(d.advance(step));
    EXPECT_DOUBLE_EQ(d.active().startTime(), 0.0);
  }
  EXPECT_TRUE(d.advance(20));
  EXPECT_DOUBLE_EQ(d.active().startTime(), 0.01);
  EXPECT_FALSE(d.hasPending());
}

TEST(PolicyDelayTest, ANewerSolveReplacesAPendingOne) {
  PolicyDelay d(3);
  d.submit(stamped(0.0), 0, 0);
  d.submit(stamped(0.01), 10, 15);
  d.submit(stamped(0.02), 20, 15);
  EXPECT_FALSE(d.advance(25));  // the first one would have been released here
  EXPECT_TRUE(d.advance(35));
  EXPECT_DOUBLE_EQ(d.active().startTime(), 0.02);
}

TEST(PolicyDelayTest, StepsRoundToTheNearestOrUp) {
  EXPECT_EQ(PolicyDelay::steps(0.010, 0.001), 10);
  EXPECT_EQ(PolicyDelay::steps(0.0104, 0.001), 10);
  EXPECT_EQ(PolicyDelay::steps(0.0101, 0.001, true), 11);
  EXPECT_EQ(PolicyDelay::steps(0.010, 0.001, true), 10);
  EXPECT_EQ(PolicyDelay::steps(0.0, 0.001, true), 0);
}

}  // namespace
}  // namespace legged_nmpc
