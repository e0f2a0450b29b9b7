#pragma once
/// @file sqp_solver.h
/// Gauss-Newton multiple-shooting SQP (paper §4.1, the Algorithm there and Algorithm 1) for a
/// ShootingProblem.
///
/// Per iteration i, around the iterate (x, u) = (x_0..x_N, u_0..u_{N-1}):
///   1. LQ approximation of every stage (parallel over nodes, one ShootingWorkspace per thread),
///      with δx_0 = x̂ − x_0: the initial state enters as a constraint of the QP, it is not
///      overwritten, so a full step (α = 1) makes x_0 = x̂ and a partial one moves it there.
///   2. QP: equality projection (eqs. 24-25) + Riccati recursion + back-substitution
///      (RiccatiSolver's per-stage kernels). Steps 1 and 2 are one pipelined parallel section
///      (PipelinedLqSolver, pipelined_lq_solve.h): each stage is projected right after its
///      approximation, by the same thread, the backward pass follows the stages as they are
///      ready, and the back-substitution the forward pass.
///   3. Filter line search, Algorithm 1 (filter_line_search.h), on the merit
///        φ(x, u) = Σ_{k<N} l_k(x_k, u_k) + l_N(x_N),
///        θ(x, u) = sqrt(‖x̂ − x_0‖² + Σ_{k<N} Δt_k (‖F_k(x_k, u_k) − x_{k+1}‖² + ‖h_k(x_k, u_k)‖²)),
///      i.e. eq. (27) with each node's defects weighted by its own interval Δt_k (docs/method_notes.md note 6; the
///      nodes may be unevenly spaced) and the initial-state defect unweighted, as in the
///      reference toolbox. The descent metric is ∇φᵀδ = Σ_k (q_kᵀδx_k + r_kᵀδu_k) + q_Nᵀδx_N
///      from the LQ gradients (δx_0 included).
///   4. Convergence (docs/method_notes.md note 9), after an accepted step of length α:
///        α·RMS(δ) < delta_tol                               → kConverged,
///        |φ_{i+1} − φ_i| < cost_tol and θ_{i+1} < g_min     → kConverged,
///      where RMS(δ) = sqrt((Σ_k ‖δx_k‖² + Σ_k ‖δu_k‖²) / ((N+1) nx + N nu)).
///      If no step length is accepted: kConverged when the full QP step is already below
///      delta_tol (nothing left to gain), otherwise kLineSearchFailed; either way the iterate is
///      kept and solve() returns (as the reference toolbox does). After max_iterations steps
///      (settings.max_iterations, or fewer for one solve) without convergence: kMaxIterations.
/// Iteration counting: see SqpResult::iterations (an LQ problem reports 2 — the exact step and
/// the confirming zero step).
///
/// Guarantees: the constructor allocates everything (LQ problem, QP solver, trajectories,
/// per-thread workspaces, thread pool). solve() checks its arguments (std::invalid_argument
/// naming expected and actual value) and then neither throws nor allocates (after the first
/// call, with verbose off); bad numbers end the solve with a status, and the returned
/// trajectories are the last finite iterate (all zero if even the guess was not finite).
/// Results do not depend on num_threads: every node's and stage's work is a pure function of
/// its inputs written into its own slot (which thread does it may vary), the recursions run in
/// their fixed order, and all sums run serially in node order.

#include <Eigen/Core>
#include <vector>

#include "legged_nmpc/common/thread_pool.h"
#include "legged_nmpc/solver/filter_line_search.h"
#include "legged_nmpc/solver/lq_problem.h"
#include "legged_nmpc/solver/lq_solution.h"
#include "legged_nmpc/solver/pipelined_lq_solve.h"
#include "legged_nmpc/solver/shooting_problem.h"
#include "legged_nmpc/solver/sqp_result.h"
#include "legged_nmpc/solver/sqp_settings.h"

namespace legged_nmpc {

/// Multiple-shooting Gauss-Newton SQP with projection, Riccati and filter line search.
class SqpSolver {
 public:
  /// Allocates everything for @p problem (which must outlive the solver; its dimensions and
  /// horizon are read once here). Throws std::invalid_argument on invalid settings or problem
  /// dimensions.
  SqpSolver(const ShootingProblem& problem, const SqpSettings& settings = {});

  SqpSolver(const SqpSolver&) = delete;
  SqpSolver& operator=(const SqpSolver&) = delete;

  /// Solves the problem from the initial state @p x0 (nx) and the guess @p x_guess (N+1
  /// states of size nx) and @p u_guess (N inputs of size nu), in at most
  /// settings().max_iterations iterations. Returns a reference to the solver's result (valid
  /// until the next solve; x_guess/u_guess may alias it, e.g. to re-solve from the last
  /// solution). Throws std::invalid_argument on wrong sizes only.
  const SqpResult& solve(const Eigen::VectorXd& x0, const std::vector<Eigen::VectorXd>& x_guess,
                         const std::vector<Eigen::VectorXd>& u_guess) {
    return solve(x0, x_guess, u_guess, settings_.max_iterations);
  }
  /// The same in at most @p max_iterations iterations: settings().max_iterations is the upper
  /// bound the buffers are sized for (result().statistics), so @p max_iterations must be in
  /// 1..settings().max_iterations, else std::invalid_argument naming the value.
  const SqpResult& solve(const Eigen::VectorXd& x0, const std::vector<Eigen::VectorXd>& x_guess,
                         const std::vector<Eigen::VectorXd>& u_guess, int max_iterations);

  /// The result of the last solve().
  const SqpResult& result() const { return result_; }
  /// Settings in use.
  const SqpSettings& settings() const { return settings_; }
  /// The problem being solved.
  const ShootingProblem& problem() const { return problem_; }
  /// The LQ approximation of the last iteration (diagnostics, tests).
  const LqProblem& lqProblem() const { return lq_; }
  /// Number of intervals N.
  int horizon() const { return n_; }
  /// State size nx.
  int stateDim() const { return nx_; }
  /// Input size nu.
  int inputDim() const { return nu_; }
  /// Threads used for the per-node work.
  int numThreads() const { return pool_.numThreads(); }

 private:
  // The implementation (sqp_solver.cpp).
  void checkArguments(const Eigen::VectorXd& x0, const std::vector<Eigen::VectorXd>& x_guess,
                      const std::vector<Eigen::VectorXd>& u_guess, int max_iterations) const;
  Merit meritOf(const std::vector<StageEvaluation>& eval, const Eigen::VectorXd& x_first) const;
  bool evaluateTrial(double alpha, Merit* trial);
  double directionalDerivative() const;
  double stepRms() const;
  void finish(SqpStatus status, const Merit& merit, QpStatus last_qp);
  void finishWithoutIterate();

  const ShootingProblem& problem_;
  const SqpSettings settings_;
  const int n_, nx_, nu_, nc_max_;
  const LqDimensions dims_;
  LqProblem lq_;          // LQ approximation of the last iteration
  LqSolution solution_;   // its QP solution
  ThreadPool pool_;
  PipelinedLqSolver lq_solver_;  // steps 1-2 on pool_; its per-thread workspaces serve step 3

  std::vector<Eigen::VectorXd> x_, u_;              // current iterate
  std::vector<Eigen::VectorXd> x_trial_, u_trial_;  // line-search trial point
  Eigen::VectorXd x_hat_;                           // initial state of this solve
  std::vector<StageEvaluation> evaluation_;         // per node, at the iterate
  std::vector<StageEvaluation> evaluation_trial_;   // per node, at the trial point
  std::vector<char> ok_;                            // per node: trial evaluation succeeded
  std::vector<double> dt_;                          // interval durations Δt_k
  double num_variables_ = 1.0;                      // (N+1) nx + N nu
  bool gains_computed_ = false;                     // the last QP computed K
  SqpResult result_;
};

}  // namespace legged_nmpc
