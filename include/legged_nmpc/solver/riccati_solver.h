#pragma once
/// @file riccati_solver.h
/// Structured LQ solver: equality projection (constraint_projection.h) + Riccati recursion on the
/// projected, unconstrained problem + back-substitution (paper §4.1.5, replacing HPIPM §4.1.6).
///
/// Backward pass, per stage k = N-1..0, on the projected stage (BA = [B~ A~], stored as BA^T,
/// H, h):
///     W   = H + BA^T P_{k+1} BA                  ((m + nx) x (m + nx), lower triangle)
///     w   = h + BA^T (P_{k+1} b~ + p_{k+1})
///     W_uu = L L^T                                (Cholesky of the input Hessian, m x m)
///     Z^T = W_xu L^-T,  z = L^-1 w_u
///     K~  = -L^-T Z,  k~ = -L^-T z                 (du~ = K~ dx + k~)
///     P_k = W_xx - Z^T Z,  p_k = w_x - Z^T z
///     c_k = c_{k+1} + c~_k + 1/2 b~^T P_{k+1} b~ + p_{k+1}^T b~ - 1/2 z^T z
/// W is formed in two parts, its first m columns [W_uu; W_xu] in the stage's factor panel and
/// W_xx straight into P_k; the panel keeps L and, in place of Z^T once P_k is done,
/// -K~^T = Z^T L^-1 (the back-substitution transposes it only when gains are asked for).
/// Forward pass: dx_0 = dx0, du~_k = K~ dx_k + k~, dx_{k+1} = A~ dx_k + B~ du~_k + b~.
/// Back-substitution: du_k = Qu [Khat dx_k + khat; du~_k], gains in the original input space
/// K_k = Qu [Khat; K~] = P K~ + K_proj, lambda_k = P_k dx_k + p_k, and the equality multipliers
/// from stationarity in du, D_k^T nu_k = -(R du + S dx + r + B^T lambda_{k+1}), solved in the
/// least-squares sense with the QR of D_k^T: nu_k = -R^-1 Q1^T (...).
///
/// Regularization: if W_uu is not positive definite (Cholesky fails), rho I is added with
/// rho = regularization_initial * max(1, max diag W_uu), multiplied by regularization_growth
/// until the Cholesky succeeds or rho exceeds regularization_max * max(1, max diag W_uu)
/// (then kNotPositiveDefinite). A regularized solve returns kRegularized and counts the stages
/// in RiccatiInfo; its step solves the convexified QP, not the original one.
///
/// Lifecycle: RiccatiSolver(dims) allocates; solve() allocates nothing.

#include <Eigen/Core>
#include <vector>

#include "legged_nmpc/solver/constraint_projection.h"
#include "legged_nmpc/solver/lq_problem.h"
#include "legged_nmpc/solver/lq_solution.h"
#include "legged_nmpc/solver/qp_status.h"

namespace legged_nmpc {

/// Numerical settings of RiccatiSolver (aggregate; defaults suit the locomotion problem).
struct RiccatiSettings {
  /// D_k is rank deficient if min |R_ii| <= rank_tolerance * max |R_ii| in the QR of D_k^T.
  double rank_tolerance = ConstraintProjection::kDefaultRankTolerance;
  /// First shift rho, relative to max(1, max diag of the input Hessian).
  double regularization_initial = 1e-9;
  /// Factor by which rho grows after each failed Cholesky.
  double regularization_growth = 100.0;
  /// Largest relative rho tried before giving up with kNotPositiveDefinite.
  double regularization_max = 1e6;
  /// Compute K and k_ff in the original input space (one nu x nu x nx product per stage). An
  /// SQP may skip them in intermediate iterations and ask for them in the last one (the MPC
  /// policy needs them). When false, solution K and k_ff are left untouched.
  bool compute_feedback_gains = true;
};

/// Diagnostics of the last solve.
struct RiccatiInfo {
  QpStatus status = QpStatus::kSuccess;  ///< Status of the last solve / phase.
  int failed_stage = -1;                 ///< Stage that caused a failure status, else -1.
  int num_regularized_stages = 0;        ///< Stages whose input Hessian needed rho > 0.
  double max_regularization = 0.0;       ///< Largest absolute rho used.
};

/// Riccati-recursion solver with equality projection for LqProblem.
class RiccatiSolver {
 public:
  /// Allocates every buffer for problems of dimensions @p dims (throws on invalid dims).
  explicit RiccatiSolver(const LqDimensions& dims, const RiccatiSettings& settings = {});

  /// Solves @p problem into @p solution (all phases). Returns kSuccess or kRegularized with a
  /// solution; otherwise the solution is zeroed and info() names the failing stage.
  QpStatus solve(const LqProblem& problem, LqSolution* solution);

  /// The three phases of solve(), serial, for measuring or testing them one at a time.
  /// Phase 1: checks dimensions and projects the equalities of every stage.
  QpStatus projectConstraints(const LqProblem& problem);
  /// Phase 2 (after projectConstraints): backward and forward Riccati passes on the projected
  /// problem. Writes solution->P, p, value_constant and dx.
  QpStatus riccatiRecursion(const LqProblem& problem, LqSolution* solution);
  /// Phase 3 (after riccatiRecursion): inputs, gains and feedforward in the original input
  /// space, costates and equality multipliers.
  QpStatus recoverSolution(const LqProblem& problem, LqSolution* solution);

  /// The per-stage kernels of solve(), for a caller that schedules them over its own threads
  /// (PipelinedLqSolver, pipelined_lq_solve.h): the one interface to them. Get one from
  /// stages(); it refers to this solver (and its projected stages, factors and info()).
  /// Every kernel is allocation-free; stage k's work reads and writes only stage k's slots
  /// (plus the neighbours named below), so which thread runs it changes no result. Order:
  ///  1. checkDimensions() once;
  ///  2. projectStage(problem, k, scratch) for every stage, concurrently for distinct k with
  ///     one ProjectionScratch per thread (makeProjectionScratch());
  ///  3. beginBackwardPass() (terminal cost), then backwardStage(k) for k = N-1..0 in this
  ///     order, each after projectStage(k) has finished (on any thread, with a happens-before
  ///     to this one); stop at the first status other than kSuccess (info() names the stage);
  ///  4. beginForwardPass() (dx_0), forwardStage(k) for k = 0..N-1 in this order (dx_{k+1}),
  ///     then endForwardPass() (the status: kRegularized if any input Hessian needed a shift);
  ///  5. recoverStage(k, scratch) after forwardStage(k) and recoverCostate(k + 1) (and, for
  ///     k = 0, recoverCostate(0)), concurrently over distinct k with one RecoveryScratch per
  ///     thread (makeRecoveryScratch()); e.g. all costates first, then all stages.
  /// A failed projectStage() or recoverStage() is recorded in info() with reportFailure()
  /// (for the first failing stage in stage order).
  class Stages {
   public:
    /// Scratch of recoverStage() (allocates).
    struct RecoveryScratch {
      Eigen::VectorXd ux;    // nu + nx
      Eigen::VectorXd vec;   // nu + nx
      Eigen::VectorXd nu_p;  // nu: equality multipliers in the projection's row order
      Eigen::MatrixXd KK;    // nu x nx: gains in rotated coordinates, consumed by the rotation
    };
    /// A projection scratch for projectStage() (allocates).
    ProjectionScratch makeProjectionScratch() const { return s_->projection_.makeScratch(); }
    /// A scratch for recoverStage() (allocates).
    RecoveryScratch makeRecoveryScratch() const { return s_->makeRecoveryScratch(); }

    /// Resets info() and checks the dimensions of @p problem (kInvalidDimensions).
    QpStatus checkDimensions(const LqProblem& problem) { return s_->checkDimensions(problem); }
    /// Projects stage @p k.
    QpStatus projectStage(const LqProblem& problem, int k, ProjectionScratch& scratch) {
      return s_->projection_.projectStage(problem.stage(k), k, scratch);
    }
    /// Terminal cost into the value function (checks @p solution's dimensions).
    QpStatus beginBackwardPass(const LqProblem& problem, LqSolution* solution) {
      return s_->beginBackwardPass(problem, solution);
    }
    /// One backward step at stage @p k.
    QpStatus backwardStage(int k, LqSolution* solution) { return s_->backwardStage(k, solution); }
    /// dx_0.
    void beginForwardPass(const LqProblem& problem, LqSolution* solution) const {
      s_->beginForwardPass(problem, solution);
    }
    /// du~_k and dx_{k+1}.
    void forwardStage(int k, LqSolution* solution) { s_->forwardStage(k, solution); }
    /// The status of the Riccati passes.
    QpStatus endForwardPass(const LqSolution* solution) { return s_->endForwardPass(solution); }
    /// Costate lambda_k = P_k dx_k + p_k (k = 0..N).
    void recoverCostate(int k, LqSolution* solution) const { s_->recoverCostate(k, solution); }
    /// Input, gains (if enabled) and equality multipliers of stage @p k (needs du~_k, which
    /// forwardStage(k) stores, and the costate of k + 1); kNumericalFailure if any of them, or
    /// the costate k + 1 (and 0, for k = 0), is not finite. Reads no other costate.
    QpStatus recoverStage(const LqProblem& problem, int k, LqSolution* solution,
                          RecoveryScratch& scratch) const {
      return s_->recoverStage(problem, k, solution, scratch);
    }
    /// Records the failure @p status of stage @p k's projection or recovery in info() and
    /// returns it.
    QpStatus reportFailure(QpStatus status, int k) { return s_->fail(status, k); }

   private:
    friend class RiccatiSolver;
    explicit Stages(RiccatiSolver* solver) : s_(solver) {}
    RiccatiSolver* s_;
  };
  /// The per-stage interface to this solver (see Stages).
  Stages stages() { return Stages(this); }

  /// Diagnostics of the last solve (or phase).
  const RiccatiInfo& info() const { return info_; }
  /// The equality projection (projected stages of the last solve).
  const ConstraintProjection& projection() const { return projection_; }
  /// Dimensions the solver was allocated for.
  const LqDimensions& dimensions() const { return dims_; }
  /// Settings in use.
  const RiccatiSettings& settings() const { return settings_; }
  /// Switches the computation of K, k_ff on or off (see RiccatiSettings). No allocation.
  void setComputeFeedbackGains(bool on) { settings_.compute_feedback_gains = on; }

 private:
  // Scratch shared by all stages (sized for the largest): per-stage copies would push the
  // working set out of cache. Only the factors of the input Hessians persist per stage.
  struct Workspace {
    Eigen::MatrixXd G;    // (m + nx) x nx_next: T P_{k+1}
    Eigen::VectorXd w;    // m + nx
    Eigen::VectorXd z;    // m: L^-1 w_u
    Eigen::MatrixXd L;    // (m + nx) x m: copy of [W_uu; W_xu] for regularization retries
    Eigen::VectorXd ux;   // nu + nx
    Eigen::VectorXd Pb;   // nx_next
    Stages::RecoveryScratch recovery;  // of the serial recoverSolution()
  };
  // What the backward pass keeps of stage k: the Cholesky factor L of the input Hessian and
  // the gains of the rotated problem, K~ as -K~^T (the forward pass's product reads
  // its columns; the back-substitution transposes it, on whichever thread recovers the stage,
  // only when gains are asked for).
  struct Factor {
    Eigen::MatrixXd LZ;  // (nu + nx) x nu: [L; -K~^T] in its first m + nx rows and m columns
    Eigen::VectorXd k;   // nu: k~ in its first m entries
    Eigen::VectorXd du;  // nu: du~ of the last forward pass in its first m entries
  };

  // The implementation (riccati_solver.cpp); the per-stage kernels behind Stages.
  QpStatus checkDimensions(const LqProblem& problem);
  QpStatus beginBackwardPass(const LqProblem& problem, LqSolution* solution);
  QpStatus backwardStage(int k, LqSolution* solution);
  QpStatus forwardPass(const LqProblem& problem, LqSolution* solution);
  void beginForwardPass(const LqProblem& problem, LqSolution* solution) const {
    solution->dx[0] = problem.dx0();
  }
  void forwardStage(int k, LqSolution* solution);
  QpStatus endForwardPass(const LqSolution* solution);
  Stages::RecoveryScratch makeRecoveryScratch() const;
  void recoverCostate(int k, LqSolution* solution) const;
  QpStatus recoverStage(const LqProblem& problem, int k, LqSolution* solution,
                        Stages::RecoveryScratch& ws) const;
  template <typename KBlock, typename KffBlock>
  void projectedGains(int k, KBlock&& K, KffBlock&& kff) const;
  QpStatus backwardStep(int k, LqSolution& sol);
  QpStatus factorInputPanel(Factor& f, int d, int m);
  static void symmetrizeFromLower(Eigen::MatrixXd& P);
  bool dimensionsMatch(const LqProblem& problem) const;
  QpStatus fail(QpStatus s, int stage);

  LqDimensions dims_;
  RiccatiSettings settings_;
  ConstraintProjection projection_;
  int nx_max_ = 1, nu_max_ = 0;
  Workspace ws_;
  std::vector<Factor> factors_;
  RiccatiInfo info_;
};

}  // namespace legged_nmpc
