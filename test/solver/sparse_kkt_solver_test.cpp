#include "legged_nmpc/testing/sparse_kkt_solver.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "legged_nmpc/testing/random_lq_problem.h"
#include "solver/lq_test_utils.h"

namespace legged_nmpc {
namespace {

TEST(SparseKktSolver, SatisfiesKktConditionsOnTrotShapedProblem) {
  std::mt19937 rng(2);
  LqProblem problem(LqDimensions::uniform(67, 24, 24, 16));
  std::vector<int> nc(67);
  for (int k = 0; k < 67; ++k) nc[k] = (k * 7) % 17;  // 0..16
  fillRandomLqProblem(nc, rng, &problem);
  SparseKktSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  ASSERT_EQ(solver.solve(problem, &s), QpStatus::kSuccess);
  const testing::KktResiduals r = testing::kktResiduals(problem, s);
  EXPECT_LE(r.stationarity_x, 1e-9);
  EXPECT_LE(r.stationarity_u, 1e-9);
  EXPECT_LE(r.dynamics, 1e-9);
  EXPECT_LE(r.equalities, 1e-9);
  int rows = 0;
  for (int n : nc) rows += n;
  EXPECT_EQ(solver.info().num_variables, 68 * 24 + 67 * 24);
  EXPECT_EQ(solver.info().num_constraints, 68 * 24 + rows);
}

// Same hand-computed double-integrator LQR as riccati_solver_test (see the derivation there).
TEST(SparseKktSolver, TinyLqrGainsAndValueFunctionFromTailProblems) {
  LqProblem problem(LqDimensions::uniform(3, 2, 1, 0));
  for (int k = 0; k < 3; ++k) {
    LqStage& s = problem.stage(k);
    s.A << 1, 1, 0, 1;
    s.B << 0, 1;
    s.Q.setIdentity();
    s.R << 1;
  }
  problem.terminal().Q.setIdentity();
  problem.dx0() << 1, 0;
  SparseKktSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  ASSERT_EQ(solver.solveWithGains(problem, &s), QpStatus::kSuccess);
  Eigen::Matrix2d P1, P0;
  P1 << 19.0 / 7, 2, 2, 4;
  P0 << 102.0 / 35, 81.0 / 35, 81.0 / 35, 158.0 / 35;
  EXPECT_LT((s.P[1] - P1).norm(), 1e-12);
  EXPECT_LT((s.P[0] - P0).norm(), 1e-12);
  EXPECT_LT((s.K[2] - Eigen::RowVector2d(0, -0.5)).norm(), 1e-12);
  EXPECT_LT((s.K[1] - Eigen::RowVector2d(-2.0 / 7, -1)).norm(), 1e-12);
  EXPECT_LT((s.K[0] - Eigen::RowVector2d(-0.4, -1.2)).norm(), 1e-12);
  EXPECT_NEAR(s.du[0](0), -0.4, 1e-12);
  EXPECT_NEAR(s.objective(), 51.0 / 35, 1e-12);
}

// The gains are defined through tail problems; check the definition on a constrained problem:
// perturbing dx0 by delta changes du_0 by K_0 delta.
TEST(SparseKktSolver, GainsPredictTheResponseToInitialStatePerturbations) {
  std::mt19937 rng(3);
  LqProblem problem(LqDimensions::uniform(6, 5, 4, 3));
  fillRandomLqProblem({3, 1, 0, 2, 3, 1}, rng, &problem);
  SparseKktSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions()), perturbed(problem.dimensions());
  ASSERT_EQ(solver.solveWithGains(problem, &s, {0}), QpStatus::kSuccess);
  const Eigen::VectorXd delta = randomGaussianMatrix(5, 1, rng);
  problem.dx0() += delta;
  ASSERT_EQ(solver.solve(problem, &perturbed), QpStatus::kSuccess);
  EXPECT_LT((perturbed.du[0] - s.du[0] - s.K[0] * delta).norm(), 1e-10);
  EXPECT_LT((perturbed.lambda[0] - s.lambda[0] - s.P[0] * delta).norm(), 1e-10);
}

TEST(SparseKktSolver, ReportsBadInput) {
  std::mt19937 rng(4);
  LqProblem problem(LqDimensions::uniform(3, 3, 2, 3));
  fillRandomLqProblem({1, 3, 0}, rng, &problem);
  SparseKktSolver solver(problem.dimensions());
  LqSolution s(problem.dimensions());
  EXPECT_EQ(solver.solve(problem, &s), QpStatus::kRankDeficientConstraints);
  problem.stage(1).setNumConstraints(2);
  // A duplicated equality row (C, D and e): constraint Jacobian and KKT matrix are singular.
  problem.stage(1).C().row(1) = problem.stage(1).C().row(0);
  problem.stage(1).D().row(1) = problem.stage(1).D().row(0);
  problem.stage(1).e()(1) = problem.stage(1).e()(0);
  EXPECT_EQ(solver.solve(problem, &s), QpStatus::kNumericalFailure);
  EXPECT_TRUE(testing::allFinite(s));
  fillRandomLqProblem({1, 2, 0}, rng, &problem);
  problem.stage(0).b(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(problem, &s), QpStatus::kNumericalFailure);
  EXPECT_TRUE(testing::allFinite(s));
  LqSolution wrong(LqDimensions::uniform(4, 3, 2, 3));
  EXPECT_EQ(solver.solve(problem, &wrong), QpStatus::kInvalidDimensions);
}

}  // namespace
}  // namespace legged_nmpc
