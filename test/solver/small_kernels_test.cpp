#include "legged_nmpc/solver/small_kernels.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>

namespace legged_nmpc {
namespace {

using kernels::Op;
using kernels::Part;
using kernels::Right;

Eigen::MatrixXd randomMatrix(int rows, int cols, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
  return m;
}

// C = C0 op X Y^T on blocks of larger matrices (leading dimensions != rows), every tile path
// (12-, 8-, 4- and 1-row tiles; 1..4-column blocks), against Eigen; entries outside the written
// part must be untouched.
// kR = kNT: C op X Y^T with Y stored n x k; kNN: C op X B with B stored k x n.
template <Part kPart, Op kOp, Right kR = Right::kNT>
void checkAgainstEigen(int m, int n, int k, std::mt19937& rng) {
  const Eigen::MatrixXd Xs = randomMatrix(m + 3, k + 1, rng);
  const Eigen::MatrixXd Ys = kR == Right::kNT ? randomMatrix(n + 2, k + 2, rng)
                                              : randomMatrix(k + 2, n + 2, rng);
  const Eigen::MatrixXd C0 = randomMatrix(m + 5, n + 1, rng);
  const auto X = Xs.block(1, 1, m, k);
  const auto Y = kR == Right::kNT ? Ys.block(2, 0, n, k) : Ys.block(2, 0, k, n);
  Eigen::MatrixXd C = C0;
  kernels::gemm<kPart, kOp, kR>(m, n, k, X.data(), static_cast<int>(Xs.outerStride()), Y.data(),
                                static_cast<int>(Ys.outerStride()), C.block(2, 1, m, n).data(),
                                static_cast<int>(C.outerStride()), C.block(2, 1, m, n).data(),
                                static_cast<int>(C.outerStride()));
  const Eigen::MatrixXd product =
      kR == Right::kNT ? Eigen::MatrixXd(X * Y.transpose()) : Eigen::MatrixXd(X * Y);
  for (int j = 0; j < C.cols(); ++j) {
    for (int i = 0; i < C.rows(); ++i) {
      const int bi = i - 2, bj = j - 1;
      const bool inside = bi >= 0 && bi < m && bj >= 0 && bj < n;
      // kLower writes rows >= the first column of the entry's 4-column block.
      const bool written = inside && (kPart == Part::kFull || bi >= bj - bj % 4);
      double expected = C0(i, j);
      if (written) {
        const double p = product(bi, bj);
        expected = kOp == Op::kAssign ? p : kOp == Op::kAdd ? C0(i, j) + p : C0(i, j) - p;
      }
      ASSERT_NEAR(C(i, j), expected, 1e-12 * (1.0 + std::abs(expected)))
          << "m " << m << " n " << n << " k " << k << " at (" << bi << ", " << bj << ")";
    }
  }
}

TEST(SmallKernels, GemmNtMatchesEigenForAllTileShapes) {
  std::mt19937 rng(7);
  for (int m = 1; m <= 29; m += 1) {  // up to 12 + 12 + 4 + 1 rows: 12-, 8- (m = 20..23), 4-row tiles, tails
    for (int n : {1, 2, 3, 4, 5, 7, 9}) {
      for (int k : {0, 1, 3, 10}) {
        checkAgainstEigen<Part::kFull, Op::kAssign>(m, n, k, rng);
        checkAgainstEigen<Part::kFull, Op::kAdd>(m, n, k, rng);
        checkAgainstEigen<Part::kFull, Op::kSubtract>(m, n, k, rng);
        checkAgainstEigen<Part::kFull, Op::kAssign, Right::kNN>(m, n, k, rng);
        checkAgainstEigen<Part::kFull, Op::kAdd, Right::kNN>(m, n, k, rng);
        checkAgainstEigen<Part::kFull, Op::kSubtract, Right::kNN>(m, n, k, rng);
      }
    }
  }
}

TEST(SmallKernels, GemmNtLowerMatchesEigenOnTheLowerTriangle) {
  std::mt19937 rng(8);
  for (int n = 1; n <= 37; n += 3) {
    for (int k : {1, 10, 24}) {
      checkAgainstEigen<Part::kLower, Op::kAdd>(n, n, k, rng);
      checkAgainstEigen<Part::kLower, Op::kSubtract>(n, n, k, rng);
      checkAgainstEigen<Part::kLower, Op::kAssign>(n, n, k, rng);
      checkAgainstEigen<Part::kLower, Op::kSubtract, Right::kNN>(n, n, k, rng);
    }
  }
}

// The out-of-place form reads C_in and leaves it alone.
TEST(SmallKernels, GemmNtFromASeparateInput) {
  std::mt19937 rng(12);
  const Eigen::MatrixXd X = randomMatrix(13, 5, rng), Y = randomMatrix(13, 5, rng);
  const Eigen::MatrixXd C_in = randomMatrix(15, 13, rng);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(14, 13);
  kernels::gemmNT<Part::kFull, Op::kSubtract>(13, 13, 5, X.data(), 13, Y.data(), 13, C_in.data(),
                                              15, C.data(), 14);
  const Eigen::MatrixXd expected = C_in.topRows(13) - X * Y.transpose();
  EXPECT_LT((C.topRows(13) - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(C.row(13).cwiseAbs().maxCoeff(), 0.0);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(13, 13);
  kernels::gemmNT<Part::kLower, Op::kAdd>(13, 13, 5, X.data(), 13, Y.data(), 13, C_in.data(), 15,
                                          L.data(), 13);
  const Eigen::MatrixXd sum = C_in.topRows(13) + X * Y.transpose();
  for (int j = 0; j < 13; ++j) {
    for (int i = j; i < 13; ++i) EXPECT_NEAR(L(i, j), sum(i, j), 1e-12);
    for (int i = 0; i < j - j % 4; ++i) EXPECT_EQ(L(i, j), 0.0) << i << ", " << j;
  }
}

TEST(SmallKernels, GemmNtOnTheRiccatiSizes) {
  std::mt19937 rng(9);
  checkAgainstEigen<Part::kFull, Op::kAssign>(34, 24, 24, rng);  // G = [B A]^T P
  checkAgainstEigen<Part::kLower, Op::kAdd>(34, 34, 24, rng);    // W += T G^T
  checkAgainstEigen<Part::kLower, Op::kSubtract>(24, 24, 10, rng);  // P -= Z^T Z
  checkAgainstEigen<Part::kLower, Op::kAdd>(34, 10, 24, rng);  // [W_uu; W_xu] += T G_u^T
}

// Part::kLower on a tall C (m > n): the lower trapezoid.
TEST(SmallKernels, GemmNtLowerTrapezoid) {
  std::mt19937 rng(13);
  for (int n : {1, 3, 4, 5, 10}) {
    for (int m : {n, n + 1, n + 7, n + 24}) {
      checkAgainstEigen<Part::kLower, Op::kAdd>(m, n, 24, rng);
      checkAgainstEigen<Part::kLower, Op::kAssign>(m, n, 5, rng);
    }
  }
}

// The panel Cholesky against Eigen's LLT of the whole symmetric matrix: its first m columns.
TEST(SmallKernels, CholeskyPanelIsTheFirstColumnsOfTheFullFactor) {
  std::mt19937 rng(10);
  for (int rows : {1, 5, 34}) {
    for (int m = 1; m <= rows; m += 3) {
      const Eigen::MatrixXd X = randomMatrix(rows, rows + 2, rng);
      const Eigen::MatrixXd A = X * X.transpose() + Eigen::MatrixXd::Identity(rows, rows);
      Eigen::MatrixXd storage = randomMatrix(rows + 3, m, rng);  // leading dimension rows + 3
      storage.topRows(rows) = A.leftCols(m);
      storage.topLeftCorner(m, m).triangularView<Eigen::StrictlyUpper>().setConstant(1e9);
      ASSERT_TRUE(kernels::choleskyPanel(rows, m, storage.data(), rows + 3));
      const Eigen::MatrixXd L = A.llt().matrixL();
      for (int j = 0; j < m; ++j) {
        for (int i = j; i < rows; ++i) {
          EXPECT_NEAR(storage(i, j), L(i, j), 1e-12 * (1.0 + std::abs(L(i, j))));
        }
      }
    }
  }
}

TEST(SmallKernels, CholeskyPanelRejectsIndefiniteAndNonFinitePivots) {
  Eigen::MatrixXd A(3, 2);
  A << 1.0, 0.0, 2.0, 1.0, 0.0, 0.0;  // W_uu = [1 2; 2 1]: indefinite
  EXPECT_FALSE(kernels::choleskyPanel(3, 2, A.data(), 3));
  A << 0.0, 0.0, 0.0, 1.0, 0.0, 0.0;  // zero pivot
  EXPECT_FALSE(kernels::choleskyPanel(3, 2, A.data(), 3));
  A << std::nan(""), 0.0, 0.0, 1.0, 0.0, 0.0;
  EXPECT_FALSE(kernels::choleskyPanel(3, 2, A.data(), 3));
  A << 1.0, 0.0, 0.0, std::numeric_limits<double>::infinity(), 0.0, 0.0;
  EXPECT_FALSE(kernels::choleskyPanel(3, 2, A.data(), 3));
}

// X T = B solved for X with T lower (solveRightLower) or upper (solveRightUpper) triangular; the
// other triangle holds NaN (the Riccati's panel has other values there), so reading it would
// show; rows of the storage below X stay untouched. 1..4-column blocks, 1..4 of them.
template <int kUpLo>
void checkRightSolve(std::mt19937& rng) {
  constexpr int kOther = kUpLo == Eigen::Lower ? Eigen::StrictlyUpper : Eigen::StrictlyLower;
  for (int m : {1, 2, 3, 4, 5, 7, 8, 9, 10, 13}) {
    Eigen::MatrixXd T = randomMatrix(m, m, rng).triangularView<kUpLo>();
    T.diagonal().array() = T.diagonal().array().abs() + 1.0;
    const Eigen::MatrixXd X = randomMatrix(13, m, rng);
    Eigen::MatrixXd storage = randomMatrix(16, m, rng);  // leading dimension 16
    storage.topRows(13) = X * T;
    const Eigen::MatrixXd below = storage.bottomRows(3);
    T.triangularView<kOther>().setConstant(std::nan(""));
    if (kUpLo == Eigen::Lower) {
      kernels::solveRightLower(13, m, T.data(), m, storage.data(), 16);
    } else {
      kernels::solveRightUpper(13, m, T.data(), m, storage.data(), 16);
    }
    EXPECT_LT((storage.topRows(13) - X).cwiseAbs().maxCoeff(), 1e-12) << "m " << m;
    EXPECT_EQ(storage.bottomRows(3), below);
  }
}

TEST(SmallKernels, SolveRightLowerInvertsTheProduct) {
  std::mt19937 rng(11);
  checkRightSolve<Eigen::Lower>(rng);
}

TEST(SmallKernels, SolveRightUpperInvertsTheProduct) {
  std::mt19937 rng(14);
  checkRightSolve<Eigen::Upper>(rng);
}

// The Riccati's layout: L and X in one panel [L; X] (X = Z^T below L, the same leading
// dimension), solved in place.
TEST(SmallKernels, SolveRightLowerInAPanelBelowItsFactor) {
  std::mt19937 rng(15);
  const int m = 10, rows = 24;
  Eigen::MatrixXd L = randomMatrix(m, m, rng).triangularView<Eigen::Lower>();
  L.diagonal().array() = L.diagonal().array().abs() + 1.0;
  const Eigen::MatrixXd X = randomMatrix(rows, m, rng);
  Eigen::MatrixXd panel(m + rows + 4, m);  // leading dimension m + rows + 4
  panel.setConstant(3.0);
  panel.topRows(m) = L;
  panel.topRows(m).triangularView<Eigen::StrictlyUpper>().setConstant(std::nan(""));
  panel.middleRows(m, rows) = X * L;
  kernels::solveRightLower(rows, m, panel.data(), static_cast<int>(panel.outerStride()),
                           panel.data() + m, static_cast<int>(panel.outerStride()));
  EXPECT_LT((panel.middleRows(m, rows) - X).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(Eigen::MatrixXd(panel.topRows(m).triangularView<Eigen::Lower>()), L);
  EXPECT_TRUE((panel.bottomRows(4).array() == 3.0).all());
}

}  // namespace
}  // namespace legged_nmpc
