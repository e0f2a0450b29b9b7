#pragma once
/// @file sparse_kkt_solver.h
/// Reference QP solver: assembles the ORIGINAL (unprojected) LqProblem as one sparse KKT system
/// and solves it with SuiteSparse UMFPACK (sparse LU with pivoting). It shares no code with the
/// Riccati solver and is used as the independent oracle in tests and as the baseline in
/// benchmarks; it allocates freely and is not meant for the control loop.
///
/// Variables z = (dx_0, du_0, dx_1, du_1, ..., dx_N); constraints, in this order per stage:
/// initial state (dx0 - dx_0 = 0, multiplier lambda_0), dynamics k (A dx_k + B du_k + b - dx_{k+1}
/// = 0, multiplier lambda_{k+1}), equalities k (C dx_k + D du_k + e = 0, multiplier nu_k) — the
/// sign convention of lq_solution.h. The KKT system [H G^T; G 0] [z; y] = -[h; g] is solved as is
/// (no regularization).
///
/// Feedback gains and the value function are not a by-product of a KKT solve; solveWithGains()
/// obtains them from the definition: the solution of the tail problem from node k is affine in
/// its initial state, so with the tail KKT factorized once,
///     K_k e_i = du_k(dx_k = e_i) - du_k(dx_k = 0),   k_ff = du_k(dx_k = 0),
///     P_k e_i = lambda_k(e_i) - lambda_k(0),          p_k = lambda_k(0),
///     value_constant_k = tail cost at dx_k = 0.

#include <memory>
#include <vector>

#include "legged_nmpc/solver/lq_problem.h"
#include "legged_nmpc/solver/lq_solution.h"
#include "legged_nmpc/solver/qp_status.h"

namespace legged_nmpc {

/// Size of the last assembled KKT system.
struct SparseKktInfo {
  int num_variables = 0;    ///< Primal variables sum nx_k + sum nu_k.
  int num_constraints = 0;  ///< Initial state + dynamics + equality rows.
  long nonzeros = 0;        ///< Nonzeros of the full (both triangles) KKT matrix.
};

/// Sparse-KKT reference solver (UMFPACK).
class SparseKktSolver {
 public:
  /// Prepares for problems of dimensions @p dims (throws std::invalid_argument on bad dims).
  explicit SparseKktSolver(const LqDimensions& dims);
  ~SparseKktSolver();
  SparseKktSolver(const SparseKktSolver&) = delete;
  SparseKktSolver& operator=(const SparseKktSolver&) = delete;

  /// Assembles, factorizes and solves; fills solution->dx, du, lambda, nu, nc (not K, P, ...).
  /// Returns kSuccess, kInvalidDimensions, kRankDeficientConstraints (nc_k > nu_k),
  /// kNumericalFailure (non-finite data, singular KKT matrix). On failure the solution is zeroed.
  QpStatus solve(const LqProblem& problem, LqSolution* solution);

  /// solve() plus K, k_ff, P, p and value_constant from tail problems (one factorization and
  /// nx_k + 1 solves per stage: slow, for tests) for the stages in @p stages (empty: all
  /// stages 0..N-1); the entries of other stages stay zero. P[N], p[N] are always set.
  QpStatus solveWithGains(const LqProblem& problem, LqSolution* solution,
                          const std::vector<int>& stages = {});

  /// Sizes of the last full-horizon KKT system.
  const SparseKktInfo& info() const { return info_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  SparseKktInfo info_;
};

}  // namespace legged_nmpc
