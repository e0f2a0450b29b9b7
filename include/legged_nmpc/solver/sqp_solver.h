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
///      (RiccatiSolver's three phases). Steps 1 and 2 are pipelined (approximateAndSolveQp):
///      each stage is projected right after its approximation, by the same thread, the backward
///      pass follows the stages as they are ready, and the back-substitution the forward pass.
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
///      without convergence: kMaxIterations.
/// Iteration counting: see SqpResult::iterations (an LQ problem reports 2 — the exact step and
/// the confirming zero step).
///
/// Guarantees: the constructor allocates everything (LQ problem, QP solver, trajectories,
/// per-thread workspaces, thread pool). solve() checks the argument sizes (std::invalid_argument
/// naming expected and actual size) and then neither throws nor allocates (after the first
/// call, with verbose off); bad numbers end the solve with a status, and the returned
/// trajectories are the last finite iterate (all zero if even the guess was not finite).
/// Results do not depend on num_threads: every node's and stage's work is a pure function of
/// its inputs written into its own slot (which thread does it may vary), the recursions run in
/// their fixed order, and all sums run serially in node order.

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <memory>
#include <vector>

#include "legged_nmpc/common/thread_pool.h"
#include "legged_nmpc/solver/filter_line_search.h"
#include "legged_nmpc/solver/lq_problem.h"
#include "legged_nmpc/solver/lq_solution.h"
#include "legged_nmpc/solver/riccati_solver.h"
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
  /// states of size nx) and @p u_guess (N inputs of size nu). Returns a reference to the
  /// solver's result (valid until the next solve; x_guess/u_guess may alias it, e.g. to
  /// re-solve from the last solution). Throws std::invalid_argument on wrong sizes only.
  const SqpResult& solve(const Eigen::VectorXd& x0, const std::vector<Eigen::VectorXd>& x_guess,
                         const std::vector<Eigen::VectorXd>& u_guess);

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
  using Clock = std::chrono::steady_clock;

  // The implementation (sqp_solver.cpp).
  static double milliseconds(Clock::time_point a, Clock::time_point b);
  static double millisecondsSince(Clock::time_point a);
  void checkArguments(const Eigen::VectorXd& x0, const std::vector<Eigen::VectorXd>& x_guess,
                      const std::vector<Eigen::VectorXd>& u_guess) const;
  Merit merit(const std::vector<StageEvaluation>& eval, const Eigen::VectorXd& x_first) const;
  bool allOk() const;

  // Time of a backward step / time of the LQ approximation + projection of a stage, used to
  // split the stages in approximateAndSolveQp(). The per-stage ratio alone does not give the
  // best split (with both threads busy a stage costs ~15 % more, shared memory bandwidth), so it
  // is found by timing, 2 threads, interleaved runs, medians in ms (SRBD / full):
  //   backward step 4.2 us: 0.12: 1.13, 0.2: 1.10, 0.3: 1.06, 0.4: 1.16, 0.5: 1.22 (SRBD);
  //   backward step 3.6 us (gains kept transposed, W_xx formed in P_k), four runs each:
  //   0.15: 0.98 / 1.18, 0.22: 0.94 / 1.18, 0.3: 0.97 / 1.25.
  static constexpr double kBackwardToStageRatio = 0.22;

  bool approximateAndSolveQp(Clock::time_point t0, Merit* merit_out, QpStatus* qp,
                             SqpIterationStats* stats);
  static void waitHint(int spins);
  QpStatus recover();
  static int firstFailedStage(const std::vector<QpStatus>& status);
  bool evaluateTrial(double alpha, Merit* trial);
  void takeAcceptedTrialPoint();
  double directionalDerivative() const;
  double stepRms() const;
  static RiccatiSettings riccatiSettings(const SqpSettings& settings);
  void finish(SqpStatus status, const Merit& merit, QpStatus last_qp);
  void zeroMultipliers();
  void finishWithoutIterate();
  void print(int iteration, const SqpIterationStats& s) const;

  const ShootingProblem& problem_;
  const SqpSettings settings_;
  const FilterLineSearchSettings line_search_settings_;
  const int n_, nx_, nu_, nc_max_;
  const LqDimensions dims_;
  LqProblem lq_;
  RiccatiSolver qp_;
  LqSolution solution_;
  ThreadPool pool_;
  std::vector<ProjectionScratch> projection_scratch_;  // one per thread
  std::vector<RiccatiSolver::RecoveryScratch> recovery_scratch_;  // one per thread
  std::vector<QpStatus> projection_status_;  // per stage, of the last projection
  // approximateAndSolveQp(): per stage, projected (ready_), back-substitution unit taken
  // (claimed_) and its status; the forward pass's progress (-1: no QP solution) and the next
  // unit for the lower-stage threads; per-thread phase times.
  std::vector<std::atomic<int>> ready_;
  std::vector<std::atomic<int>> claimed_;
  std::vector<QpStatus> recovery_status_;
  std::atomic<int> forward_progress_{0};
  std::atomic<int> next_low_unit_{0};
  std::vector<double> lq_seconds_, projection_seconds_;
  std::vector<std::unique_ptr<ShootingWorkspace>> workspaces_;

  std::vector<Eigen::VectorXd> x_, u_;              // current iterate
  std::vector<Eigen::VectorXd> x_trial_, u_trial_;  // line-search trial point
  Eigen::VectorXd x_hat_;                           // initial state of this solve
  std::vector<StageEvaluation> evaluation_;         // per node, at the iterate
  std::vector<StageEvaluation> evaluation_trial_;   // per node, at the trial point
  std::vector<char> ok_;                            // per node: evaluation succeeded
  std::vector<double> dt_;                          // interval durations Δt_k
  double num_variables_ = 1.0;                      // (N+1) nx + N nu
  bool gains_computed_ = false;                     // the last QP computed K
  SqpResult result_;
};

}  // namespace legged_nmpc
