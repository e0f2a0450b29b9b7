#include "legged_nmpc/solver/constraint_projection.h"

#include <gtest/gtest.h>

#include <array>
#include <random>

#include "legged_nmpc/testing/random_lq_problem.h"

namespace legged_nmpc {
namespace {

// Checks stage 0 of @p problem after projection: Qu is orthogonal, Q2 spans null(D), the
// recovered input satisfies the equality for any (dx, du~), and the projected cost and
// dynamics equal the original ones evaluated at the recovered input (paper eqs. 24-26).
void expectProjectionReproducesStage(const LqProblem& problem, std::mt19937& rng) {
  ConstraintProjection projection(problem.dimensions());
  ASSERT_EQ(projection.project(problem), QpStatus::kSuccess);
  const ProjectedStage& ps = projection.projected(0);
  const LqStage& st = problem.stage(0);
  const int nx = st.nx(), nu = st.nu(), nc = st.numConstraints();
  const int m = nu - nc;
  ASSERT_EQ(ps.nc, nc);
  ASSERT_EQ(ps.m, m);
  const Eigen::MatrixXd Qu = projection.rotationMatrix(0);
  EXPECT_LT((Qu.transpose() * Qu - Eigen::MatrixXd::Identity(nu, nu)).norm(), 1e-13);
  EXPECT_LT((st.D() * Qu.rightCols(m)).norm(), 1e-12);
  const Eigen::MatrixXd Bt = ps.BAt.topRows(m).transpose();
  const Eigen::MatrixXd At = ps.BAt.middleRows(m, nx).transpose();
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

TEST(ConstraintProjection, ProjectedStageReproducesOriginalCostAndDynamics) {
  std::mt19937 rng(13);
  for (int nc : {0, 1, 5, 14, 16, 24}) {
    LqProblem problem(LqDimensions::uniform(1, 24, 24, 24));
    fillRandomLqProblem({nc}, rng, &problem);
    SCOPED_TRACE(nc);
    expectProjectionReproducesStage(problem, rng);
  }
}

// Every contact combination of the legged pattern (unit "force = 0" rows, velocity rows on the
// joint velocities only): the structure is detected (ns = 3 per swing leg, G = the 12 joint
// velocities) and the projection is still exact.
TEST(ConstraintProjection, LeggedPatternIsDetectedAndProjectedExactly) {
  std::mt19937 rng(15);
  for (int pattern = 0; pattern < 16; ++pattern) {
    const std::array<bool, 4> stance = {(pattern & 1) != 0, (pattern & 2) != 0,
                                        (pattern & 4) != 0, (pattern & 8) != 0};
    LqProblem problem(LqDimensions::uniform(1, 24, 24, 16));
    fillRandomLqProblem({0}, rng, &problem);
    fillLeggedConstraintPattern(stance, rng, &problem.stage(0));
    SCOPED_TRACE(pattern);
    expectProjectionReproducesStage(problem, rng);
    ConstraintProjection projection(problem.dimensions());
    ASSERT_EQ(projection.project(problem), QpStatus::kSuccess);
    int swing = 0;
    for (bool s : stance) swing += s ? 0 : 1;
    EXPECT_EQ(projection.projected(0).ns, 3 * swing);
    EXPECT_EQ(projection.projected(0).nG, 12);
  }
}

// A selected input ("force = 0" row with C = 0 and D_ij = 1) is recovered as exactly -e_i for
// every dx and du~: the swing force of the step is exact, not 1e-18.
TEST(ConstraintProjection, SelectedInputsAreRecoveredExactly) {
  std::mt19937 rng(16);
  LqProblem problem(LqDimensions::uniform(1, 24, 24, 16));
  fillRandomLqProblem({0}, rng, &problem);
  fillLeggedConstraintPattern({true, false, false, true}, rng, &problem.stage(0));
  ConstraintProjection projection(problem.dimensions());
  ASSERT_EQ(projection.project(problem), QpStatus::kSuccess);
  const LqStage& st = problem.stage(0);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd dx = 1e3 * randomGaussianMatrix(24, 1, rng);
    const Eigen::VectorXd dut = 1e3 * randomGaussianMatrix(projection.projected(0).m, 1, rng);
    Eigen::VectorXd du(24), work(24);
    projection.recoverInput(0, dx, dut, du, work);
    // Rows 3..5 select f_RF (inputs 3..5), rows 7..9 select f_LH (inputs 6..8).
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(du(3 + i), -st.e()(3 + i));
      EXPECT_EQ(du(6 + i), -st.e()(7 + i));
    }
  }
}

// Structure that the legged pattern does not have but other problems may: selection rows with
// a non-zero C and a non-unit pivot, general rows that also touch selected columns, a second
// unit row on an already selected column, inputs in no constraint at all.
TEST(ConstraintProjection, MixedSelectionAndGeneralRowsAreProjectedExactly) {
  std::mt19937 rng(17);
  LqProblem problem(LqDimensions::uniform(1, 6, 8, 6));
  fillRandomLqProblem({0}, rng, &problem);
  LqStage& st = problem.stage(0);
  st.setNumConstraints(5);
  st.C() = randomGaussianMatrix(5, 6, rng);
  st.D().setZero();
  st.D()(0, 2) = -3.5;                                  // selection of input 2, C row non-zero
  st.D().row(1) << 0.5, 0, 1.5, 0, -2.0, 0, 0, 0;        // general: touches selected input 2
  st.D()(2, 5) = 0.25;                                  // selection of input 5
  st.D().row(3) << 0, 0, 2.0, 0, 1.0, 0, 0, 0;          // general (input 2 is taken)
  st.D().row(4) << 0, 0, 0, 0, 1.0, 0, 0, 0.7;           // general
  st.e() = randomGaussianMatrix(5, 1, rng);
  expectProjectionReproducesStage(problem, rng);
  ConstraintProjection projection(problem.dimensions());
  ASSERT_EQ(projection.project(problem), QpStatus::kSuccess);
  EXPECT_EQ(projection.projected(0).ns, 2);
  EXPECT_EQ(projection.projected(0).nG, 3);  // inputs 0, 4, 7; inputs 1, 3, 6 stay free
}

// A selection row with C = 0 before one with C != 0 (Khat's first row is exactly zero, the second
// is not: 0 < khat_zero_rows < ns), general rows touching both selected inputs, on a stage
// whose state is smaller than the next one's (the scratch's leading dimensions exceed nx).
TEST(ConstraintProjection, ZeroAndNonZeroSelectionRowsWithGeneralRowsAreProjectedExactly) {
  std::mt19937 rng(18);
  LqDimensions dims;
  dims.nx = {4, 6};
  dims.nu = {8};
  dims.nc_max = {6};
  LqProblem problem(dims);
  fillRandomLqProblem({0}, rng, &problem);
  LqStage& st = problem.stage(0);
  st.setNumConstraints(5);
  st.C() = randomGaussianMatrix(5, 4, rng);
  st.C().row(0).setZero();
  st.D().setZero();
  st.D()(0, 2) = 1.0;                                   // selection of input 2, C row zero
  st.D()(1, 5) = -2.0;                                  // selection of input 5, C row non-zero
  st.D().row(2) << 0.5, 0, 1.5, 0, -2.0, 0.3, 0, 0;      // general: inputs 2 and 5 too
  st.D().row(3) << 0, 0, 2.0, 0, 1.0, -1.0, 0, 0;        // general
  st.D().row(4) << 0.2, 0, 0, 0, 1.0, 0, 0, 0.7;         // general
  st.e() = randomGaussianMatrix(5, 1, rng);
  expectProjectionReproducesStage(problem, rng);
  ConstraintProjection projection(problem.dimensions());
  ASSERT_EQ(projection.project(problem), QpStatus::kSuccess);
  EXPECT_EQ(projection.projected(0).ns, 2);
  EXPECT_EQ(projection.projected(0).khat_zero_rows, 1);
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
  // Two unit rows on the same input: the second has no support left -> rank deficient.
  problem.stage(1).D() << 0, 2.0, 0, 0, -1.0, 0;
  EXPECT_EQ(projection.project(problem), QpStatus::kRankDeficientConstraints);
  EXPECT_EQ(projection.failedStage(), 1);
  // A selection row plus a general row parallel to it on the selected input only.
  problem.stage(1).D() << 0, 2.0, 0, 0, 1e-14, 0;
  problem.stage(1).D()(1, 1) = 3.0;
  problem.stage(1).D()(1, 2) = 1e-300;
  EXPECT_EQ(projection.project(problem), QpStatus::kRankDeficientConstraints);
}

}  // namespace
}  // namespace legged_nmpc
