#pragma once
/// @file sqp_settings.h
/// Settings of the Gauss-Newton multiple-shooting SQP (sqp_solver.h). Defaults are the paper's
/// (Table 3, Algorithm 1) with the constants of docs/method_notes.md notes 6, 9 and docs/method_notes.md reference defaults.

#include <string>

#include "legged_nmpc/common/config.h"
#include "legged_nmpc/solver/filter_line_search.h"

namespace legged_nmpc {

/// SqpSolver settings (aggregate; one documented default per field).
struct SqpSettings {
  /// Most SQP iterations (QP solves) per solve() (paper Table 3: 10; real-time iteration: 1).
  int max_iterations = 10;
  /// Converged when the RMS of the accepted step, α·sqrt(Σ‖δx_k‖² + Σ‖δu_k‖²) / sqrt(n_total)
  /// over all N+1 states and N inputs, is below this (reference toolbox deltaTol, docs/method_notes.md note 9).
  double delta_tol = 1e-4;
  /// Converged when |φ_{i+1} − φ_i| < cost_tol and θ_{i+1} < g_min (docs/method_notes.md note 9; toolbox costTol).
  double cost_tol = 1e-4;
  /// The constants of the filter line search (Algorithm 1: θ_max, θ_min, η, γ, γ_α, α_min);
  /// g_min is also the convergence test's bound on θ. YAML section `line_search`.
  FilterLineSearchSettings line_search;
  /// Threads for the per-node work (LQ approximation, projection and back-substitution, with
  /// the Riccati recursion pipelined behind them; line-search evaluations), >= 1; the caller is
  /// one of them. Results are bit-identical for every thread count.
  int num_threads = 2;
  /// Return the feedback gains K_k of the last QP in SqpResult (else K_k = 0: feedforward).
  bool use_feedback_policy = true;
  /// Print one line per iteration to stdout (allocates; keep off in the control loop).
  bool verbose = false;

  /// Throws std::invalid_argument naming the first field out of range (max_iterations >= 1,
  /// tolerances >= 0, 0 <= g_min <= g_max, 0 < alpha_decay < 1, 0 < alpha_min <= 1,
  /// num_threads >= 1).
  void validate() const;
};

/// Reads every SqpSettings field from the map @p node; all keys are required and an unknown,
/// missing or malformed key (or a value validate() rejects) throws ConfigError naming the file
/// and the key. Keys are the field names: max_iterations, delta_tol, cost_tol, line_search
/// (a map: g_max, g_min, armijo_factor, gamma_c, alpha_decay, alpha_min), num_threads,
/// use_feedback_policy, verbose.
SqpSettings loadSqpSettings(const ConfigNode& node);

}  // namespace legged_nmpc
