#include "legged_nmpc/solver/constraint_projection.h"

#include <gtest/gtest.h>

#include <random>

#include "legged_nmpc/solver/random_lq_problem.h"

namespace legged_nmpc {
namespace {

// For random stages: Qu is orthogonal, Q2 spans null(D), the recovered input satisfies the
// equality for any (dx, du~), and the projected cost and dynamics equal the original ones
// evaluated at the recovered input (paper eqs. 24-26).
TEST(ConstraintProjection, ProjectedStageReproducesOriginalCostAndDynamics) {
  std::mt19937 rng(13);
  const int nx = 24, nu = 24;
  for (int nc : {0, 1, 5, 14, 16, 24}) {
    LqProblem problem(LqDimensions::uniform(1, nx, nu, 24));
    fillRandomLqProblem({nc}, rng, &problem);
    ConstraintProjection projection(problem.dimensions());
    ASSERT_EQ(projection.project(problem), QpStatus::kSuccess);
    const ProjectedStage& ps = projection.projected(0);
    const LqStage& st = problem.stage(0);
    const int m = nu - nc;
    ASSERT_EQ(ps.nc, nc);
    ASSERT_EQ(ps.m, m);
    if (nc > 0) {
      EXPECT_LT((ps.Qu.transpose() * ps.Qu - Eigen::MatrixXd::Identity(nu, nu)).norm(), 1e-13);
      EXPECT_LT((st.D() * ps.Qu.rightCols(m)).norm(), 1e-12);
    }
    const Eigen::MatrixXd Bt = ps.BA.leftCols(m), At = ps.BA.middleCols(m, nx);
    Eigen::MatrixXd H = ps.H.topLeftCorner(m + nx, m + nx).selfadjointView<Eigen::Lower>();
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::VectorXd dx = randomGaussianMatrix(nx, 1, rng);
      const Eigen::VectorXd dut = randomGaussianMatrix(m, 1, rng);
      Eigen::VectorXd du(nu), work(nu);
      projection.recoverInput(0, dx, dut, du, work);
      EXPECT_LT((st.C() * dx + st.D() * du + st.e()).norm(), 1e-11);
      const Eigen::VectorXd next = st.A * dx + st.B * du + st.b;
      EXPECT_LT((At * dx + Bt * dut + ps.b - next).norm(), 1e-11);
      const double cost = 0.5 * dx.dot(st.Q * dx) + du.dot(st.S * dx) + 0.5 * du.dot(st.R * du) +
                          st.q.dot(dx) + st.r.dot(du);
      Eigen::VectorXd z(m + nx);
      z << dut, dx;
      const double projected = 0.5 * z.dot(H * z) + ps.h.head(m + nx).dot(z) + ps.c;
      EXPECT_NEAR(projected, cost, 1e-11 * std::max(1.0, std::abs(cost))) << "nc " << nc;
    }
  }
}

TEST(ConstraintProjection, ReportsRankDeficiencyAndOverdeterminedStages) {
  std::mt19937 rng(14);
  LqProblem problem(LqDimensions::uniform(3, 4, 3, 4));
  fillRandomLqProblem({2, 4, 0}, rng, &problem);
  ConstraintProjection projection(problem.dimensions());
  EXPECT_EQ(projection.project(problem), QpStatus::kRankDeficientConstraints);
  EXPECT_EQ(projection.failedStage(), 1);
  problem.stage(1).setNumConstraints(2);
  problem.stage(1).D().row(1).setZero();
  EXPECT_EQ(projection.project(problem), QpStatus::kRankDeficientConstraints);
  EXPECT_EQ(projection.failedStage(), 1);
  problem.stage(1).D().row(1) = randomGaussianMatrix(1, 3, rng);
  EXPECT_EQ(projection.project(problem), QpStatus::kSuccess);
  EXPECT_EQ(projection.failedStage(), -1);
}

}  // namespace
}  // namespace legged_nmpc
