#include "legged_nmpc/ocp/cost/relaxed_barrier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {
namespace {

// |a − b| ≤ tol · max(1, |b|).
void expectRelNear(double a, double b, double tol, const std::string& what) {
  EXPECT_LE(std::abs(a - b), tol * std::max(1.0, std::abs(b))) << what << ": " << a << " vs " << b;
}

TEST(RelaxedBarrier, DefaultsAreTheReferenceValues) {
  const RelaxedBarrier barrier;
  EXPECT_EQ(barrier.mu(), 0.1);
  EXPECT_EQ(barrier.delta(), 5.0);
}

TEST(RelaxedBarrier, ValuesOfBothBranches) {
  const RelaxedBarrier barrier({0.1, 5.0});
  // Log branch.
  EXPECT_DOUBLE_EQ(barrier.value(10.0), -0.1 * std::log(10.0));
  EXPECT_DOUBLE_EQ(barrier.derivative(10.0), -0.01);
  EXPECT_DOUBLE_EQ(barrier.secondDerivative(10.0), 0.001);
  // Quadratic branch at z = 0: ((0 − 2δ)/δ)² = 4, so B = μ/2·(4 − 1) − μ ln δ.
  EXPECT_DOUBLE_EQ(barrier.value(0.0), 0.05 * 3.0 - 0.1 * std::log(5.0));
  EXPECT_DOUBLE_EQ(barrier.derivative(0.0), 0.1 * (-10.0) / 25.0);
  EXPECT_DOUBLE_EQ(barrier.secondDerivative(0.0), 0.1 / 25.0);
  // Finite for violated constraints.
  EXPECT_TRUE(std::isfinite(barrier.value(-1e3)));
  const BarrierExpansion e = barrier.expansion(2.0);
  EXPECT_EQ(e.value, barrier.value(2.0));
  EXPECT_EQ(e.first, barrier.derivative(2.0));
  EXPECT_EQ(e.second, barrier.secondDerivative(2.0));
}

TEST(RelaxedBarrier, DerivativesMatchCentralDifferences) {
  std::mt19937 rng(5);
  for (const RelaxedBarrierSettings settings :
       {RelaxedBarrierSettings{0.1, 5.0}, RelaxedBarrierSettings{1.0, 0.5},
        RelaxedBarrierSettings{0.01, 20.0}}) {
    const RelaxedBarrier barrier(settings);
    const double d = settings.delta;
    std::uniform_real_distribution<double> z_dist(-3.0 * d, 6.0 * d);
    for (int i = 0; i < 500; ++i) {
      const double z = z_dist(rng);
      const double h = 1e-6 * std::max(1.0, std::abs(z));
      if (std::abs(z - d) < 2 * h) continue;  // the stencil would straddle the branch switch
      const double fd1 = (barrier.value(z + h) - barrier.value(z - h)) / (2 * h);
      const double fd2 = (barrier.derivative(z + h) - barrier.derivative(z - h)) / (2 * h);
      expectRelNear(fd1, barrier.derivative(z), 1e-6, "B'(" + std::to_string(z) + ")");
      expectRelNear(fd2, barrier.secondDerivative(z), 1e-6, "B''(" + std::to_string(z) + ")");
    }
  }
}

TEST(RelaxedBarrier, IsC2AtDelta) {
  for (const RelaxedBarrierSettings settings :
       {RelaxedBarrierSettings{0.1, 5.0}, RelaxedBarrierSettings{1.0, 0.5}}) {
    const RelaxedBarrier barrier(settings);
    const double d = settings.delta;
    const double below = std::nextafter(d, 0.0);  // quadratic branch
    // Value, slope and curvature of both branches at δ agree (the log branch at δ itself).
    EXPECT_NEAR(barrier.value(below), barrier.value(d), 1e-14);
    EXPECT_NEAR(barrier.derivative(below), barrier.derivative(d), 1e-14);
    EXPECT_NEAR(barrier.secondDerivative(below), barrier.secondDerivative(d), 1e-14);
    EXPECT_DOUBLE_EQ(barrier.value(d), -settings.mu * std::log(d));
    EXPECT_DOUBLE_EQ(barrier.derivative(d), -settings.mu / d);
    EXPECT_DOUBLE_EQ(barrier.secondDerivative(d), settings.mu / (d * d));
  }
}

TEST(RelaxedBarrier, IsStrictlyConvexAndDecreasing) {
  const RelaxedBarrier barrier;
  double previous = barrier.value(-20.0);
  for (double z = -19.9; z < 60.0; z += 0.1) {
    EXPECT_LT(barrier.value(z), previous) << z;
    EXPECT_LT(barrier.derivative(z), 0.0) << z;
    EXPECT_GT(barrier.secondDerivative(z), 0.0) << z;
    previous = barrier.value(z);
  }
}

TEST(RelaxedBarrier, RejectsBadParametersAndLoadsStrictly) {
  EXPECT_THROW(RelaxedBarrier({0.0, 5.0}), std::invalid_argument);
  EXPECT_THROW(RelaxedBarrier({0.1, -1.0}), std::invalid_argument);
  const ConfigNode root = ConfigNode::loadString("barrier: {mu: 0.2, delta: 3.0}", "task.yaml");
  const RelaxedBarrierSettings s = loadRelaxedBarrierSettings(root.child("barrier"));
  EXPECT_EQ(s.mu, 0.2);
  EXPECT_EQ(s.delta, 3.0);
  try {
    loadRelaxedBarrierSettings(
        ConfigNode::loadString("barrier: {mu: 0.2, delta: 0}", "task.yaml").child("barrier"));
    ADD_FAILURE() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("task.yaml: key 'barrier.delta'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(loadRelaxedBarrierSettings(
                   ConfigNode::loadString("barrier: {mu: 0.2}", "task.yaml").child("barrier")),
               ConfigError);
  EXPECT_THROW(loadRelaxedBarrierSettings(
                   ConfigNode::loadString("barrier: {mu: 0.2, delta: 1, eps: 2}", "task.yaml")
                       .child("barrier")),
               ConfigError);
}

}  // namespace
}  // namespace legged_nmpc
