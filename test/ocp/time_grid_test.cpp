#include "legged_nmpc/ocp/time_grid.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace legged_nmpc {
namespace {

void expectValid(const TimeGrid& grid, double t0, const std::vector<double>& switches) {
  ASSERT_EQ(static_cast<int>(grid.times().size()), grid.numIntervals() + 1);
  EXPECT_EQ(grid.time(0), t0);
  EXPECT_NEAR(grid.time(grid.numIntervals()), t0 + grid.horizon(), 1e-12);
  for (int k = 0; k < grid.numIntervals(); ++k) {
    EXPECT_GT(grid.duration(k), 0.0) << "interval " << k;
  }
  for (double s : switches) {
    if (s <= t0 + TimeGrid::kMinInterval || s >= t0 + grid.horizon() - TimeGrid::kMinInterval) {
      continue;
    }
    bool found = false;
    for (int k = 0; k <= grid.numIntervals(); ++k) found = found || grid.time(k) == s;
    EXPECT_TRUE(found) << "switch " << s << " has no node";
  }
}

TEST(TimeGrid, UniformWithoutSwitches) {
  TimeGrid grid(67, 1.0);
  grid.build(2.0, {});
  expectValid(grid, 2.0, {});
  for (int k = 0; k < 67; ++k) EXPECT_NEAR(grid.duration(k), 1.0 / 67, 1e-12);
}

TEST(TimeGrid, TrotSwitchesBecomeNodesAndNIsFixed) {
  TimeGrid grid(67, 1.0);
  const std::vector<double> switches = {0.35, 0.70, 1.05};
  EXPECT_EQ(grid.build(0.1, switches), 3);  // all three are inside (0.1, 1.1)
  expectValid(grid, 0.1, switches);
  EXPECT_EQ(grid.numIntervals(), 67);
}

TEST(TimeGrid, NearestNodeMovesAndTheOthersAreRespaced) {
  TimeGrid grid(10, 1.0);
  grid.build(0.0, {0.33});
  // The node nearest to 0.33 on the 0.1 grid is node 3.
  EXPECT_EQ(grid.time(3), 0.33);
  EXPECT_TRUE(grid.isAnchored(3));
  EXPECT_NEAR(grid.time(1), 0.11, 1e-15);
  EXPECT_NEAR(grid.time(2), 0.22, 1e-15);
  for (int k = 3; k < 10; ++k) EXPECT_NEAR(grid.duration(k), 0.67 / 7, 1e-15);
}

TEST(TimeGrid, TwoSwitchesWantingTheSameNodeTakeTheNextOne) {
  TimeGrid grid(10, 1.0);
  grid.build(0.0, {0.30, 0.32});
  EXPECT_EQ(grid.time(3), 0.30);
  EXPECT_EQ(grid.time(4), 0.32);
  expectValid(grid, 0.0, {0.30, 0.32});
}

TEST(TimeGrid, SwitchesAtTheEdgesGetNoNodeAndKeepIntervalsPositive) {
  TimeGrid grid(10, 1.0);
  EXPECT_EQ(grid.build(0.0, {0.0, 1e-6, 0.5, 0.5 + 1e-6, 1.0 - 1e-6, 1.0, 1.7}), 1);
  expectValid(grid, 0.0, {0.5});
}

TEST(TimeGrid, ManySwitchesCrowdedAtTheEndStillFit) {
  TimeGrid grid(10, 1.0);
  std::vector<double> switches;
  for (int i = 0; i < 9; ++i) switches.push_back(0.9 + 0.01 * i);  // 9 switches, 9 interior nodes
  EXPECT_EQ(grid.build(0.0, switches), 9);
  expectValid(grid, 0.0, switches);
  // More switches than interior nodes: the extra ones are skipped, the grid stays valid.
  switches.push_back(0.995);
  grid.build(0.0, switches);
  for (int k = 0; k < 10; ++k) EXPECT_GT(grid.duration(k), 0.0);
}

TEST(TimeGrid, RandomSchedules) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  TimeGrid grid(67, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> switches;
    double t = 0.3 + 0.2 * uni(rng);
    while (t < 1.6) {
      switches.push_back(t);
      t += 0.02 + 0.4 * uni(rng);
    }
    const double t0 = 0.3 + 0.3 * uni(rng);
    grid.build(t0, switches);
    expectValid(grid, t0, switches);
  }
}

TEST(TimeGrid, MidpointIsInsideTheInterval) {
  TimeGrid grid(5, 1.0);
  grid.build(1.0, {1.31});
  for (int k = 0; k < 5; ++k) {
    EXPECT_GT(grid.midpoint(k), grid.time(k));
    EXPECT_LT(grid.midpoint(k), grid.time(k + 1));
  }
}

TEST(TimeGrid, RejectsBadArguments) {
  EXPECT_THROW(TimeGrid(0, 1.0), std::invalid_argument);
  EXPECT_THROW(TimeGrid(10, 0.0), std::invalid_argument);
  EXPECT_THROW(TimeGrid(10, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
