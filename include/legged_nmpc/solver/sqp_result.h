#pragma once
/// @file sqp_result.h
/// Outcome of SqpSolver::solve(): status, the optimized trajectories with the feedback policy
/// and multipliers of the last QP, and per-iteration statistics.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "legged_nmpc/solver/filter_line_search.h"
#include "legged_nmpc/solver/qp_status.h"

namespace legged_nmpc {

/// Why solve() stopped. kConverged and kMaxIterations return a usable iterate; the others
/// return the last finite iterate (never NaN) and should not be trusted as a plan.
enum class SqpStatus {
  kConverged,         ///< Step RMS < delta_tol, or |Δφ| < cost_tol with θ < g_min.
  kMaxIterations,     ///< max_iterations QP steps taken without meeting a convergence test (the
                      ///< normal outcome of a real-time iteration with max_iterations = 1).
  kLineSearchFailed,  ///< No step length >= alpha_min was acceptable; the iterate is unchanged.
  kQpFailed,          ///< The QP had no solution (indefinite, rank-deficient equalities, sizes).
  kNumericalFailure,  ///< Non-finite data: initial state, guess, problem evaluation or QP.
};

/// Name for logs and diagnostics ("converged", "max_iterations", ...; snake case, as every
/// status enum of the library).
inline const char* to_string(SqpStatus status) {
  switch (status) {
    case SqpStatus::kConverged:
      return "converged";
    case SqpStatus::kMaxIterations:
      return "max_iterations";
    case SqpStatus::kLineSearchFailed:
      return "line_search_failed";
    case SqpStatus::kQpFailed:
      return "qp_failed";
    case SqpStatus::kNumericalFailure:
      return "numerical_failure";
  }
  return "unknown";
}

/// True for the statuses whose iterate is a valid (possibly not converged) solution.
inline bool isUsable(SqpStatus status) {
  return status == SqpStatus::kConverged || status == SqpStatus::kMaxIterations;
}

/// Statistics of one SQP iteration (one LQ approximation + QP + line search).
struct SqpIterationStats {
  double cost = 0.0;                    ///< φ at the iterate the QP was built around.
  double constraint_violation = 0.0;    ///< θ at that iterate (see sqp_solver.h for θ).
  double directional_derivative = 0.0;  ///< ∇φᵀδx of the full QP step.
  double qp_step_rms = 0.0;             ///< RMS of the full QP step (α = 1).
  double step_rms = 0.0;                ///< RMS of the accepted step α·δ (0 if none).
  double alpha = 0.0;                   ///< Accepted step length (0 if none).
  double cost_after = 0.0;              ///< φ after the step (= cost if no step).
  double constraint_violation_after = 0.0;  ///< θ after the step.
  int line_search_trials = 0;               ///< Trial points evaluated.
  FilterStepType step_type = FilterStepType::kNone;  ///< Branch of Algorithm 1 that accepted.
  QpStatus qp_status = QpStatus::kSuccess;           ///< Status of this iteration's QP.
  /// Wall time of the pipelined section: LQ approximation, equality projection and Riccati
  /// backward pass (they overlap when multithreaded, see PipelinedLqSolver).
  double factorization_ms = 0.0;
  /// Time spent in the LQ approximation of all nodes, summed over threads (with one thread,
  /// its part of factorization_ms; with T threads it can exceed that wall time).
  double lq_approximation_ms = 0.0;
  double projection_ms = 0.0;  ///< Time spent in the equality projection, summed over threads.
  double backward_ms = 0.0;    ///< Time of the backward steps (one thread, serial).
  /// Riccati forward pass + back-substitution (gains, multipliers), wall time from the end of
  /// the backward pass (if the backward pass stopped early: the rest of the section).
  double riccati_ms = 0.0;
  double line_search_ms = 0.0;       ///< All trial evaluations of the line search (parallel).
  double total_ms = 0.0;             ///< The whole iteration.
};

/// Result of SqpSolver::solve() (preallocated by the solver; solve() returns a reference).
struct SqpResult {
  SqpStatus status = SqpStatus::kMaxIterations;  ///< Why the solve stopped.
  /// SQP iterations performed = QP subproblems solved = statistics.size(). An iteration whose
  /// step is below delta_tol is counted: a problem the first QP step solves exactly (an LQ
  /// problem) reports iterations == 2 — step 1 with α = 1, step 2 of RMS ≈ 0 confirming it —
  /// the counting of the reference toolbox and of the paper's Table 2.
  int iterations = 0;
  double cost = std::numeric_limits<double>::infinity();  ///< φ of the returned iterate.
  /// θ of the returned iterate (+inf if it could not be evaluated).
  double constraint_violation = std::numeric_limits<double>::infinity();
  double total_ms = 0.0;  ///< Wall time of solve().

  std::vector<double> time;           ///< N+1 node times t_k (s).
  std::vector<Eigen::VectorXd> x;     ///< N+1 states, nx each.
  std::vector<Eigen::VectorXd> u;     ///< N inputs, nu each.
  /// N feedback gains (nu x nx) in the original input space from the last QP of the
  /// solve: u(x) = u_k + K_k (x − x_k). They belong to the linearization at the iterate before
  /// the last step (after convergence that step is below delta_tol). Zero if
  /// use_feedback_policy is false, if that QP failed or none was solved, or if a later LQ
  /// approximation failed (kNumericalFailure; it overwrote part of that QP's data).
  std::vector<Eigen::MatrixXd> K;
  /// N+1 costates λ_k (nx) of the last QP (convention of lq_solution.h: the multiplier of
  /// x_{k+1} = F_k(x_k, u_k) is λ_{k+1}, of x_0 = x̂ it is λ_0). Zero if the last QP failed,
  /// none was solved, or a later LQ approximation failed.
  std::vector<Eigen::VectorXd> lambda;
  /// N equality multipliers ν_k of the last QP, each of size nc_max; the first nc[k] are active.
  std::vector<Eigen::VectorXd> nu;
  std::vector<int> nc;  ///< N active equality rows of the last QP.
  /// One entry per iteration (capacity max_iterations, so filling it does not allocate).
  std::vector<SqpIterationStats> statistics;

  /// Sizes every trajectory for N = @p n intervals, @p nx states, @p nu inputs and @p nc_max
  /// equality rows (all zero) and reserves @p max_iterations statistics. Allocates.
  void allocate(int n, int nx, int nu, int nc_max, int max_iterations);
  /// Zeroes K, lambda, nu and nc (no QP to take them from), keeping their sizes.
  void zeroMultipliers();
};

/// Prints @p s as the row of iteration @p iteration (0-based; the column header before
/// iteration 0) of the SQP log to stdout.
void printIterationStats(int iteration, const SqpIterationStats& s);

}  // namespace legged_nmpc
