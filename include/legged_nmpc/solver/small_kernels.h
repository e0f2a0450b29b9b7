#pragma once
/// @file small_kernels.h
/// Dense kernels for the small matrices of the Riccati recursion (sizes ~10..50), where Eigen's
/// general products lose time to packing, dispatch and remainder handling.
///
/// - gemmNT / gemmNN: C = C_in op X Y^T / C_in op X B (op: =, +, -), all column-major, full or
///   lower triangle.
///   Register-blocked in 12 x 4 tiles of C: per k, three vector loads of a column of X and four
///   broadcasts of Y's entries, twelve fused multiply-adds into twelve accumulators that stay in
///   registers for the whole k loop (eight, in 8 x 4 tiles, leave the FMA units waiting on their
///   latency). Rows are processed in tiles of 12,
///   then at most one of 8, then 4; 1..3 rows left over are the tail of a 4-row tile that ends
///   at the last row (its first rows recomputed, not stored), so no padding is needed and nothing
///   outside the matrices is read or written. (Without AVX the twelve accumulators spill: the
///   portable path is correct, not fast.)
/// - choleskyPanel: the first m columns of a Cholesky factor (L and A_21 L^-T in one pass).
/// - solveRightLower / solveRightUpper: X L^-1 / X U^-1, by blocks of 4 columns.
///
/// Written with GCC/Clang vector extensions (4 doubles): AVX2+FMA code under -march=native,
/// pairs of SSE2 operations otherwise, scalar loops on other compilers; no intrinsics, no
/// alignment requirements. All pointers are raw column-major storage with leading dimensions
/// (outer strides), which is what Eigen's MatrixXd and its blocks give (data(), outerStride()).
/// What they gain is in README.md "Benchmarks" (BM_RiccatiTrot).

#include <algorithm>
#include <cmath>
#include <cstring>

namespace legged_nmpc {
namespace kernels {

#if defined(__GNUC__) || defined(__clang__)
#define LEGGED_NMPC_HAS_VECTOR_EXTENSIONS 1
typedef double Vec4 __attribute__((vector_size(32)));

// Vec4 never passes by value through a function (that would change the ABI without -mavx and
// make GCC say so): loads, stores and the update of C take references.
inline void load4(Vec4& v, const double* p) { std::memcpy(&v, p, sizeof(v)); }
inline void store4(double* p, const Vec4& v) { std::memcpy(p, &v, sizeof(v)); }
#endif

/// The right factor of a product: C op X Y^T with Y (n x k) column-major (kNT), or C op X B with
/// B (k x n) column-major (kNN). Either way the kernel reads one entry per (column j, k index p).
enum class Right { kNT, kNN };

/// The leading dimension (outer stride) of an Eigen column-major matrix or block, as the kernels
/// take it.
template <typename Matrix>
inline int ld(const Matrix& m) {
  return static_cast<int>(m.outerStride());
}

/// Which part of C a product updates.
enum class Part { kFull, kLower };
/// How the product goes into C: C = P, C += P or C -= P.
enum class Op { kAssign, kAdd, kSubtract };

namespace detail {

// Entry (column j, index p) of the right factor with leading dimension ld.
template <Right kR>
inline double rightAt(const double* y, int ld, int j, int p) {
  return kR == Right::kNT ? y[j + p * ld] : y[p + j * ld];
}

#ifdef LEGGED_NMPC_HAS_VECTOR_EXTENSIONS
// Stores 4 entries of C at c: the product p combined with C_in at c_in.
template <Op kOp>
inline void update4(double* c, const double* c_in, const Vec4& p) {
  if (kOp == Op::kAssign) {
    store4(c, p);
    return;
  }
  Vec4 v;
  load4(v, c_in);
  if (kOp == Op::kAdd) {
    v += p;
  } else {
    v -= p;
  }
  store4(c, v);
}

// C(i:i+4NV, j:j+NC) = C_in op X(i:i+4NV, :) Y(j:j+NC, :)^T: NV x NC accumulators (NV = 2 or
// 3 vectors of a column of X per k, NC broadcasts of Y).
template <int NV, int NC, Op kOp, Right kR>
inline void tileRows(int k, const double* x, int ldx, const double* y, int ldy, double* c,
                     int ldc, const double* ci, int ldi) {
  Vec4 acc[NV][NC];
  for (int v = 0; v < NV; ++v) {
    for (int q = 0; q < NC; ++q) acc[v][q] = Vec4{};
  }
  for (int p = 0; p < k; ++p) {
    Vec4 a[NV];
    for (int v = 0; v < NV; ++v) load4(a[v], x + p * ldx + 4 * v);
    for (int q = 0; q < NC; ++q) {
      const double yq = rightAt<kR>(y, ldy, q, p);
      const Vec4 b = {yq, yq, yq, yq};
      for (int v = 0; v < NV; ++v) acc[v][q] += a[v] * b;
    }
  }
  for (int q = 0; q < NC; ++q) {
    for (int v = 0; v < NV; ++v) update4<kOp>(c + q * ldc + 4 * v, ci + q * ldi + 4 * v, acc[v][q]);
  }
}

// Rows i..i+4NV of a block of NC columns, for a runtime nc (1..4).
template <int NV, Op kOp, Right kR>
inline void tileRows(int nc, int k, const double* x, int ldx, const double* y, int ldy,
                     double* c, int ldc, const double* ci, int ldi) {
  switch (nc) {
    case 4: tileRows<NV, 4, kOp, kR>(k, x, ldx, y, ldy, c, ldc, ci, ldi); break;
    case 3: tileRows<NV, 3, kOp, kR>(k, x, ldx, y, ldy, c, ldc, ci, ldi); break;
    case 2: tileRows<NV, 2, kOp, kR>(k, x, ldx, y, ldy, c, ldc, ci, ldi); break;
    default: tileRows<NV, 1, kOp, kR>(k, x, ldx, y, ldy, c, ldc, ci, ldi); break;
  }
}

// C(i:i+4, j:j+NC) = C_in op X(i:i+4, :) Y(j:j+NC, :)^T for the rows first..3 of the tile
// (first > 0: the tail of a matrix whose rows before were written by earlier tiles; they are
// recomputed but not stored).
template <int NC, Op kOp, Right kR>
inline void tile4(int first, int k, const double* x, int ldx, const double* y, int ldy,
                  double* c, int ldc, const double* ci, int ldi) {
  Vec4 acc[NC];
  for (int q = 0; q < NC; ++q) acc[q] = Vec4{};
  for (int p = 0; p < k; ++p) {
    Vec4 a;
    load4(a, x + p * ldx);
    for (int q = 0; q < NC; ++q) {
      const double yq = rightAt<kR>(y, ldy, q, p);
      acc[q] += a * Vec4{yq, yq, yq, yq};
    }
  }
  for (int q = 0; q < NC; ++q) {
    double* cq = c + q * ldc;
    const double* iq = ci + q * ldi;
    if (first == 0) {
      update4<kOp>(cq, iq, acc[q]);
      continue;
    }
    for (int r = first; r < 4; ++r) {
      cq[r] = kOp == Op::kAssign ? acc[q][r] : kOp == Op::kAdd ? iq[r] + acc[q][r]
                                                               : iq[r] - acc[q][r];
    }
  }
}
#endif

// C(i, j:j+nc) = C_in op X(i, :) Y(j:j+nc, :)^T, one row (also the portable fallback).
template <Op kOp, Right kR>
inline void tile1(int nc, int k, const double* x, int ldx, const double* y, int ldy, double* c,
                  int ldc, const double* ci, int ldi) {
  for (int q = 0; q < nc; ++q) {
    double acc = 0.0;
    for (int p = 0; p < k; ++p) acc += x[p * ldx] * rightAt<kR>(y, ldy, q, p);
    const double in = kOp == Op::kAssign ? 0.0 : ci[q * ldi];
    c[q * ldc] = kOp == Op::kAssign ? acc : kOp == Op::kAdd ? in + acc : in - acc;
  }
}

// Rows [i0, m) of the column block j..j+nc of C.
template <Op kOp, Right kR>
inline void columnBlock(int i0, int m, int nc, int k, const double* x, int ldx, const double* y,
                        int ldy, double* c, int ldc, const double* ci, int ldi) {
  int i = i0;
#ifdef LEGGED_NMPC_HAS_VECTOR_EXTENSIONS
  // 12-row tiles (12 accumulators hide the latency of the fused multiply-adds better than 8),
  // then at most one 8-row tile.
  for (; i + 12 <= m; i += 12) {
    tileRows<3, kOp, kR>(nc, k, x + i, ldx, y, ldy, c + i, ldc, ci + i, ldi);
  }
  if (i + 8 <= m) {
    tileRows<2, kOp, kR>(nc, k, x + i, ldx, y, ldy, c + i, ldc, ci + i, ldi);
    i += 8;
  }
  // 4-row tiles, then 1..3 rows left as the tail of the 4-row tile ending at row m.
  while (i < m && m >= 4) {
    const int s = std::min(i, m - 4), first = i - s;
    switch (nc) {
      case 4: tile4<4, kOp, kR>(first, k, x + s, ldx, y, ldy, c + s, ldc, ci + s, ldi); break;
      case 3: tile4<3, kOp, kR>(first, k, x + s, ldx, y, ldy, c + s, ldc, ci + s, ldi); break;
      case 2: tile4<2, kOp, kR>(first, k, x + s, ldx, y, ldy, c + s, ldc, ci + s, ldi); break;
      default: tile4<1, kOp, kR>(first, k, x + s, ldx, y, ldy, c + s, ldc, ci + s, ldi); break;
    }
    i = s + 4;
  }
#endif
  for (; i < m; ++i) tile1<kOp, kR>(nc, k, x + i, ldx, y, ldy, c + i, ldc, ci + i, ldi);
}

}  // namespace detail

/// C = X Y^T, C = C_in + X Y^T or C = C_in - X Y^T (kOp) for X (m x k, leading dimension ldx),
/// Y (n x k, ldy), C and C_in (m x n, ldc and ldi), all column-major; C_in may be C itself (then
/// C += / -= X Y^T). Part::kLower (m >= n) computes the lower triangle (the lower trapezoid if
/// m > n) only, at the granularity of 4-column blocks: it also writes the entries above the
/// diagonal inside the 4 x 4 diagonal blocks (with the same formula), and nothing else above
/// the diagonal.
template <Part kPart = Part::kFull, Op kOp = Op::kAdd, Right kR = Right::kNT>
inline void gemm(int m, int n, int k, const double* x, int ldx, const double* y, int ldy,
                 const double* c_in, int ldi, double* c, int ldc) {
  for (int j = 0; j < n; j += 4) {
    const int nc = n - j < 4 ? n - j : 4;
    const int i0 = kPart == Part::kLower ? j : 0;
    const double* yj = kR == Right::kNT ? y + j : y + j * ldy;
    detail::columnBlock<kOp, kR>(i0, m, nc, k, x, ldx, yj, ldy, c + j * ldc, ldc,
                                 c_in + j * ldi, ldi);
  }
}

/// C = C_in op X Y^T (see gemm).
template <Part kPart = Part::kFull, Op kOp = Op::kAdd>
inline void gemmNT(int m, int n, int k, const double* x, int ldx, const double* y, int ldy,
                   const double* c_in, int ldi, double* c, int ldc) {
  gemm<kPart, kOp, Right::kNT>(m, n, k, x, ldx, y, ldy, c_in, ldi, c, ldc);
}

/// gemmNT in place: C op= X Y^T (kAssign: C = X Y^T).
template <Part kPart = Part::kFull, Op kOp = Op::kAdd>
inline void gemmNT(int m, int n, int k, const double* x, int ldx, const double* y, int ldy,
                   double* c, int ldc) {
  gemm<kPart, kOp, Right::kNT>(m, n, k, x, ldx, y, ldy, c, ldc, c, ldc);
}

/// C = C_in op X B for B (k x n, ldb) column-major (see gemm).
template <Part kPart = Part::kFull, Op kOp = Op::kAdd>
inline void gemmNN(int m, int n, int k, const double* x, int ldx, const double* b, int ldb,
                   const double* c_in, int ldi, double* c, int ldc) {
  gemm<kPart, kOp, Right::kNN>(m, n, k, x, ldx, b, ldb, c_in, ldi, c, ldc);
}

/// gemmNN in place: C op= X B.
template <Part kPart = Part::kFull, Op kOp = Op::kAdd>
inline void gemmNN(int m, int n, int k, const double* x, int ldx, const double* b, int ldb,
                   double* c, int ldc) {
  gemm<kPart, kOp, Right::kNN>(m, n, k, x, ldx, b, ldb, c, ldc, c, ldc);
}

/// Cholesky of the leading m x m block of the column-major panel A (rows x m, rows >= m, leading
/// dimension lda), in place and left-looking by blocks of 4 columns: on success the lower
/// triangle of the leading block holds L (A_11 = L L^T) and the rows below hold A_21 L^-T, i.e.
/// the panel holds the first m columns of the Cholesky factor of any symmetric matrix whose first
/// m columns are A. The result depends only on the lower triangle of the leading block (the
/// entries above the diagonal of its 4 x 4 diagonal blocks go into the block updates and are
/// overwritten with values nothing reads). Each block column is first updated
/// by all the columns before it in one register-blocked product (instead of one thin product
/// per column), then factored column by column. Returns false (A partly overwritten) at the first
/// pivot that is not positive and finite.
inline bool choleskyPanel(int rows, int m, double* a, int lda) {
  constexpr int kBlock = 4;
  for (int j0 = 0; j0 < m; j0 += kBlock) {
    const int nb = std::min(kBlock, m - j0);
    if (j0 > 0) {
      gemmNT<Part::kFull, Op::kSubtract>(rows - j0, nb, j0, a + j0, lda, a + j0, lda,
                                         a + j0 + j0 * lda, lda);
    }
    for (int j = j0; j < j0 + nb; ++j) {
      double* aj = a + j * lda;
      for (int p = j0; p < j; ++p) {
        const double* ap = a + p * lda;
        const double l = ap[j];
        for (int i = j; i < rows; ++i) aj[i] -= ap[i] * l;
      }
      const double pivot = aj[j];
      if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
      const double d = std::sqrt(pivot), inv = 1.0 / d;
      aj[j] = d;
      for (int i = j + 1; i < rows; ++i) aj[i] *= inv;
    }
  }
  return true;
}

/// X := X L^-1 for lower triangular L (m x m, ldl) and X (rows x m, ldx), column-major: the
/// right-side solve X L = B by blocks of 4 columns from the last: block j0..j0+4 -= X(:, j0+4..)
/// L(j0+4.., j0..j0+4) in one register-blocked product over the contiguous rows, then the 4 x 4
/// triangle column by column (an axpy per entry and the division by L(j, j)).
inline void solveRightLower(int rows, int m, const double* l, int ldl, double* x, int ldx) {
  constexpr int kBlock = 4;
  for (int j1 = m; j1 > 0; j1 -= kBlock) {
    const int j0 = std::max(0, j1 - kBlock);
    if (j1 < m) {
      gemmNN<Part::kFull, Op::kSubtract>(rows, j1 - j0, m - j1, x + j1 * ldx, ldx,
                                         l + j1 + j0 * ldl, ldl, x + j0 * ldx, ldx);
    }
    for (int j = j1 - 1; j >= j0; --j) {
      double* xj = x + j * ldx;
      for (int p = j + 1; p < j1; ++p) {
        const double lpj = l[p + j * ldl];
        const double* xp = x + p * ldx;
        for (int i = 0; i < rows; ++i) xj[i] -= xp[i] * lpj;
      }
      const double inv = 1.0 / l[j + j * ldl];
      for (int i = 0; i < rows; ++i) xj[i] *= inv;
    }
  }
}

/// X := X U^-1 for upper triangular U (m x m, ldu) and X (rows x m, ldx), column-major: the
/// right-side solve X U = B by blocks of 4 columns from the first: block j0..j0+4 -= X(:, ..j0)
/// U(..j0, j0..j0+4) in one register-blocked product, then the 4 x 4 triangle column by column.
inline void solveRightUpper(int rows, int m, const double* u, int ldu, double* x, int ldx) {
  constexpr int kBlock = 4;
  for (int j0 = 0; j0 < m; j0 += kBlock) {
    const int j1 = std::min(m, j0 + kBlock);
    if (j0 > 0) {
      gemmNN<Part::kFull, Op::kSubtract>(rows, j1 - j0, j0, x, ldx, u + j0 * ldu, ldu,
                                         x + j0 * ldx, ldx);
    }
    for (int j = j0; j < j1; ++j) {
      double* xj = x + j * ldx;
      for (int p = j0; p < j; ++p) {
        const double upj = u[p + j * ldu];
        const double* xp = x + p * ldx;
        for (int i = 0; i < rows; ++i) xj[i] -= xp[i] * upj;
      }
      const double inv = 1.0 / u[j + j * ldu];
      for (int i = 0; i < rows; ++i) xj[i] *= inv;
    }
  }
}

}  // namespace kernels
}  // namespace legged_nmpc
