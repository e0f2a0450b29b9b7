#pragma once
/// @file pipelined_lq_solve.h
/// Steps 1 and 2 of an SQP iteration (sqp_solver.h) as one pipelined parallel section: the LQ
/// approximation of every node (ShootingProblem::approximateStage / approximateTerminal) and
/// the QP solution by RiccatiSolver's per-stage kernels (RiccatiSolver::Stages): equality
/// projection, backward pass, forward pass, back-substitution. Each stage is projected right
/// after its approximation, by the same thread (its LQ data still in that core's cache), the
/// backward pass follows the stages as they become ready and the back-substitution follows the
/// forward pass (the schedule: pipelined_lq_solve.cpp).
///
/// Results do not depend on the number of threads: every node's and stage's work is a pure
/// function of its inputs written into its own slot (which thread does it may vary) and the
/// recursions run in their fixed order (the kernels and the order of RiccatiSolver::solve()),
/// so the results are bit-identical for any thread count.
///
/// Lifecycle: the constructor allocates everything (the QP solver, per thread one workspace of
/// the problem and the scratch of the projection and the back-substitution); solve() and
/// computeFeedbackGains() neither allocate nor throw.

#include <Eigen/Core>
#include <atomic>
#include <memory>
#include <vector>

#include "legged_nmpc/common/thread_pool.h"
#include "legged_nmpc/solver/constraint_projection.h"
#include "legged_nmpc/solver/lq_problem.h"
#include "legged_nmpc/solver/lq_solution.h"
#include "legged_nmpc/solver/qp_status.h"
#include "legged_nmpc/solver/riccati_solver.h"
#include "legged_nmpc/solver/shooting_problem.h"
#include "legged_nmpc/solver/sqp_result.h"

namespace legged_nmpc {

/// LQ approximation + QP solution of one SQP iteration, pipelined over a ThreadPool.
class PipelinedLqSolver {
 public:
  /// What solve() produced.
  struct Outcome {
    /// Every node was approximated (finite). If false, nothing else is valid, and the failed
    /// section has overwritten part of the previous LQ problem and QP factors.
    bool approximated = false;
    /// The QP's status (when approximated): the first projection failure in stage order, else
    /// the backward pass's, else the forward pass's (kSuccess or kRegularized: a solution)
    /// unless a stage's back-substitution failed (the first in stage order).
    QpStatus qp = QpStatus::kInvalidDimensions;
  };

  /// Allocates for LQ problems of dimensions @p dims approximating @p problem, run on @p pool
  /// (both must outlive the solver). Throws std::invalid_argument on invalid dims or if
  /// problem.makeWorkspace() returns null.
  PipelinedLqSolver(const ShootingProblem& problem, const LqDimensions& dims, ThreadPool& pool);

  PipelinedLqSolver(const PipelinedLqSolver&) = delete;
  PipelinedLqSolver& operator=(const PipelinedLqSolver&) = delete;

  /// Approximates the problem around the iterate @p x (N+1 states), @p u (N inputs), with the
  /// initial state as the constraint δx_0 = @p x_hat − x_0, into @p lq, and solves that QP into
  /// @p solution (K and k_ff only if @p compute_gains). Writes every node's merit contributions
  /// at the iterate into @p evaluation (N+1 entries) and the phase times into @p stats
  /// (factorization_ms, riccati_ms, lq_approximation_ms, projection_ms, backward_ms).
  Outcome solve(const Eigen::VectorXd& x_hat, const std::vector<Eigen::VectorXd>& x,
                const std::vector<Eigen::VectorXd>& u, bool compute_gains, LqProblem* lq,
                LqSolution* solution, std::vector<StageEvaluation>* evaluation,
                SqpIterationStats* stats);

  /// The feedback gains of the last solve() (one that had a solution, without compute_gains),
  /// from its factors, parallel over stages: the back-substitution again, with gains, into
  /// @p solution (the inputs, costates and multipliers come out identical). @p lq and
  /// @p solution are those of that solve(), unchanged since. kSuccess, or the status of the
  /// first stage whose back-substitution failed.
  QpStatus computeFeedbackGains(const LqProblem& lq, LqSolution* solution);

  /// The problem workspace of pool thread @p thread, for the caller's own parallel loops on
  /// the same pool between solves (e.g. line-search evaluations).
  ShootingWorkspace& workspace(int thread) {
    return *workspaces_[static_cast<std::size_t>(thread)];
  }

 private:
  const ShootingProblem& problem_;
  ThreadPool& pool_;
  const int n_;
  RiccatiSolver riccati_;
  std::vector<std::unique_ptr<ShootingWorkspace>> workspaces_;  // one per thread
  std::vector<ProjectionScratch> projection_scratch_;           // one per thread
  std::vector<RiccatiSolver::Stages::RecoveryScratch> recovery_scratch_;  // one per thread
  std::vector<char> approximated_;           // per node: its approximation succeeded
  std::vector<QpStatus> projection_status_;  // per stage, of the last projection
  // solve(): per stage, projected (ready_), back-substitution unit taken (claimed_) and its
  // status; the forward pass's progress (-1: no QP solution) and the next unit for the
  // lower-stage threads; per-thread phase times.
  std::vector<std::atomic<int>> ready_;
  std::vector<std::atomic<int>> claimed_;
  std::vector<QpStatus> recovery_status_;
  std::atomic<int> forward_progress_{0};
  std::atomic<int> next_low_unit_{0};
  std::vector<double> lq_seconds_, projection_seconds_;
};

}  // namespace legged_nmpc
