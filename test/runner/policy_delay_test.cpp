/// Tests of the latency model (policy_delay.h).

#include "legged_nmpc/runner/policy_delay.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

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

// A latency longer than the MPC period: every solve is released at its own step, in order
// (the loop used to postpone the pending policy at each new solve and never released any).
TEST(PolicyDelayTest, SolvesInFlightAreReleasedInOrderWhenTheLatencyExceedsThePeriod) {
  const long period = 10, delay = 25;
  PolicyDelay d(3, PolicyDelay::slotsFor(delay, period));
  d.submit(stamped(0.0), 0, 0);
  std::vector<double> activated;
  for (long step = 1; step <= 100; ++step) {
    if (d.advance(step)) activated.push_back(d.active().startTime());
    if (step % period == 0) d.submit(stamped(0.001 * static_cast<double>(step)), step, delay);
    EXPECT_LE(d.numPending(), 3);
  }
  // Solved at 10, 20, ..., 70: released at 35, 45, ..., 95.
  const std::vector<double> expected = {0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07};
  ASSERT_EQ(activated.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_DOUBLE_EQ(activated[i], expected[i]);
  EXPECT_EQ(d.releaseStep(), 105);
}

TEST(PolicyDelayTest, TheNewestDueSolveWinsAndReleasesNeverOvertake) {
  PolicyDelay d(3, 4);
  d.submit(stamped(0.0), 0, 0);
  d.submit(stamped(0.01), 10, 15);  // due at 25
  d.submit(stamped(0.02), 20, 2);   // due at 22, but not before the older one: 25
  EXPECT_FALSE(d.advance(24));
  EXPECT_TRUE(d.advance(25));  // both are due: the newest becomes active
  EXPECT_DOUBLE_EQ(d.active().startTime(), 0.02);
  EXPECT_FALSE(d.hasPending());
  d.submit(stamped(0.03), 30, 5);
  d.submit(stamped(0.04), 31, 0);  // no delay: active at once, the older one in flight dropped
  EXPECT_DOUBLE_EQ(d.active().startTime(), 0.04);
  EXPECT_FALSE(d.advance(40));
  EXPECT_DOUBLE_EQ(d.active().startTime(), 0.04);
}

TEST(PolicyDelayTest, AFullQueueReplacesItsNewestPendingSolve) {
  PolicyDelay d(3, 2);
  d.submit(stamped(0.0), 0, 0);
  d.submit(stamped(0.01), 10, 30);  // due at 40
  d.submit(stamped(0.02), 20, 30);  // due at 50
  d.submit(stamped(0.03), 30, 30);  // full: replaces the 0.02 one, due at 60
  EXPECT_EQ(d.numPending(), 2);
  EXPECT_TRUE(d.advance(40));
  EXPECT_DOUBLE_EQ(d.active().startTime(), 0.01);
  EXPECT_FALSE(d.advance(50));
  EXPECT_TRUE(d.advance(60));
  EXPECT_DOUBLE_EQ(d.active().startTime(), 0.03);
  EXPECT_THROW(PolicyDelay(3, 0), std::invalid_argument);
}

TEST(PolicyDelayTest, SlotsCoverTheSolvesInFlight) {
  EXPECT_EQ(PolicyDelay::slotsFor(10, 10), 2);
  EXPECT_EQ(PolicyDelay::slotsFor(9, 10), 1);
  EXPECT_EQ(PolicyDelay::slotsFor(0, 10), 1);
  EXPECT_EQ(PolicyDelay::slotsFor(25, 10), 3);
  EXPECT_EQ(PolicyDelay::slotsFor(25, 0), 26);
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
