/// Tests of the generator behind every Riccati, projection and SQP test and benchmark
/// (random_lq_problem.h): it delivers the structure it promises (SPD stage Hessians, positive
/// definite R, the trot's equality pattern, full-row-rank D, A near the identity), and it is
/// deterministic per seed.

#include "legged_nmpc/testing/random_lq_problem.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>

namespace legged_nmpc {
namespace {

double minEigenvalue(const Eigen::MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues().minCoeff();
}

int rankOf(const Eigen::MatrixXd& m) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(m);
  qr.setThreshold(1e-10);
  return static_cast<int>(qr.rank());
}

TEST(RandomLqProblem, GaussianEntriesHaveZeroMeanAndUnitVarianceAndRepeatPerSeed) {
  std::mt19937 a(7), b(7), c(8);
  const Eigen::MatrixXd m = randomGaussianMatrix(300, 200, a);
  const double n = static_cast<double>(m.size());
  const double mean = m.mean();
  const double variance = (m.array() - mean).square().sum() / (n - 1);
  // Standard errors: 1 / sqrt(n) for the mean, sqrt(2 / n) for the variance; 5 sigma.
  EXPECT_LT(std::abs(mean), 5.0 / std::sqrt(n));
  EXPECT_NEAR(variance, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_EQ(m, randomGaussianMatrix(300, 200, b));
  EXPECT_NE(m, randomGaussianMatrix(300, 200, c));
}

TEST(RandomLqProblem, SpdMatricesAreSymmetricWithEigenvaluesAtLeastEps) {
  std::mt19937 rng(3);
  for (int n : {1, 5, 24, 48}) {
    const Eigen::MatrixXd m = randomSpdMatrix(n, 0.1, rng);
    // Symmetric to rounding only: L L^T goes through Eigen's blocked product, which does not
    // sum (i, j) and (j, i) in the same order (measured up to 1 ulp apart).
    EXPECT_LE((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-15 * m.cwiseAbs().maxCoeff()) << n;
    // L L^T / n is positive semidefinite, so eps I lifts every eigenvalue to at least eps.
    EXPECT_GE(minEigenvalue(m), 0.1 - 1e-12) << n;
  }
}

TEST(RandomLqProblem, FilledStagesAreWellPosed) {
  const std::vector<int> nc = {0, 3, 7, 12, 5};
  LqDimensions dims = LqDimensions::uniform(5, 12, 12, 12);
  LqProblem problem(dims);
  std::mt19937 rng(11);
  const double eps = 0.05;
  fillRandomLqProblem(nc, rng, &problem, eps);
  for (int k = 0; k < problem.horizon(); ++k) {
    SCOPED_TRACE("stage " + std::to_string(k));
    const LqStage& s = problem.stage(k);
    const int nx = s.nx(), nu = s.nu();
    Eigen::MatrixXd h(nx + nu, nx + nu);
    h << s.Q, s.S.transpose(), s.S, s.R;
    EXPECT_GE(minEigenvalue(h), eps - 1e-12);  // the stage Hessian is SPD ...
    EXPECT_GE(minEigenvalue(s.R), eps - 1e-12);  // ... so is R (a principal block)
    EXPECT_LE((s.Q - s.Q.transpose()).cwiseAbs().maxCoeff(), 1e-15 * s.Q.cwiseAbs().maxCoeff());
    EXPECT_LE((s.R - s.R.transpose()).cwiseAbs().maxCoeff(), 1e-15 * s.R.cwiseAbs().maxCoeff());
    // A = I + 0.3 G / sqrt(nx): ||A - I||_F^2 has mean 0.09 nx1 (G has nx1 nx unit-variance
    // entries); within a factor 2 either side for a 12 x 12 block.
    const double off = (s.A - Eigen::MatrixXd::Identity(nx, nx)).squaredNorm();
    EXPECT_GT(off, 0.5 * 0.09 * nx);
    EXPECT_LT(off, 2.0 * 0.09 * nx);
    ASSERT_EQ(s.numConstraints(), nc[static_cast<std::size_t>(k)]);
    EXPECT_EQ(rankOf(s.D()), s.numConstraints());  // dense Gaussian: full row rank
    EXPECT_TRUE(s.b.allFinite() && s.q.allFinite() && s.r.allFinite() && s.e().allFinite());
  }
  EXPECT_GE(minEigenvalue(problem.terminal().Q), eps - 1e-12);
  // Deterministic per rng state.
  LqProblem again(dims);
  std::mt19937 rng2(11);
  fillRandomLqProblem(nc, rng2, &again, eps);
  for (int k = 0; k < problem.horizon(); ++k) {
    EXPECT_EQ(problem.stage(k).A, again.stage(k).A);
    EXPECT_EQ(problem.stage(k).D(), again.stage(k).D());
  }
  EXPECT_EQ(problem.dx0(), again.dx0());
}

// The trot-shaped problem: 67 stages of nx = nu = 24 with 14 equality rows each; LF + RH in
// stance for stages 0-22, RF + LH for 23-45, LF + RH again for 46-66 (0.35 s phases of 15 ms
// stages). A stance leg has 3 foot-velocity rows (D on the 12 joint velocities only, dense C);
// a swing leg has 3 "force = 0" rows (unit rows of D on its own force, C = 0) and 1
// normal-velocity row. D has full row rank 14.
TEST(RandomLqProblem, TrotShapedProblemHasTheTrotsEqualityPattern) {
  const LqProblem p = makeTrotShapedLqProblem(42);
  ASSERT_EQ(p.horizon(), 67);
  for (int k = 0; k < p.horizon(); ++k) {
    SCOPED_TRACE("stage " + std::to_string(k));
    const LqStage& s = p.stage(k);
    ASSERT_EQ(s.nx(), 24);
    ASSERT_EQ(s.nu(), 24);
    ASSERT_EQ(s.numConstraints(), 14);
    const bool lf_rh = k < 23 || k >= 46;
    const std::array<bool, 4> stance = {lf_rh, !lf_rh, !lf_rh, lf_rh};
    const Eigen::MatrixXd C = s.C(), D = s.D();
    int row = 0;
    for (int leg = 0; leg < 4; ++leg) {
      const int velocity_rows = stance[static_cast<std::size_t>(leg)] ? 3 : 1;
      if (!stance[static_cast<std::size_t>(leg)]) {
        for (int i = 0; i < 3; ++i, ++row) {
          Eigen::RowVectorXd unit = Eigen::RowVectorXd::Zero(24);
          unit(3 * leg + i) = 1.0;
          EXPECT_EQ(D.row(row), unit) << "leg " << leg << " force row " << i;
          EXPECT_EQ(C.row(row).norm(), 0.0) << "leg " << leg;
        }
      }
      for (int i = 0; i < velocity_rows; ++i, ++row) {
        EXPECT_EQ(D.row(row).head(12).norm(), 0.0) << "leg " << leg << ": no force in a row";
        EXPECT_GT(D.row(row).tail(12).cwiseAbs().minCoeff(), 0.0) << "leg " << leg;
        EXPECT_GT(C.row(row).cwiseAbs().minCoeff(), 0.0) << "leg " << leg;
      }
    }
    EXPECT_EQ(row, 14);
    EXPECT_EQ(rankOf(D), 14);
    Eigen::MatrixXd h(48, 48);
    h << s.Q, s.S.transpose(), s.S, s.R;
    EXPECT_GE(minEigenvalue(h), 0.1 - 1e-12);
  }
  // Seeded: the same seed repeats the problem, another does not.
  const LqProblem q = makeTrotShapedLqProblem(42), r = makeTrotShapedLqProblem(43);
  EXPECT_EQ(p.stage(30).C(), q.stage(30).C());
  EXPECT_EQ(p.stage(30).A, q.stage(30).A);
  EXPECT_NE(p.stage(30).A, r.stage(30).A);
}

TEST(RandomLqProblem, DenseTrotShapedProblemHasDenseFullRankD) {
  const LqProblem p = makeDenseTrotShapedLqProblem(42);
  ASSERT_EQ(p.horizon(), 67);
  for (int k = 0; k < p.horizon(); ++k) {
    const LqStage& s = p.stage(k);
    ASSERT_EQ(s.numConstraints(), 14);
    EXPECT_GT(s.D().cwiseAbs().minCoeff(), 0.0) << k;
    EXPECT_EQ(rankOf(s.D()), 14) << k;
  }
}

}  // namespace
}  // namespace legged_nmpc
