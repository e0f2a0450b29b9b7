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
#include <algorithm>
#include <cmath>
#include <vector>

#include "legged_nmpc/solver/constraint_projection.h"
#include "legged_nmpc/solver/lq_problem.h"
#include "legged_nmpc/solver/lq_solution.h"
#include "legged_nmpc/solver/qp_status.h"
#include "legged_nmpc/solver/small_kernels.h"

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
  explicit RiccatiSolver(const LqDimensions& dims, const RiccatiSettings& settings = {})
      : dims_((dims.validate(), dims)),
        settings_(settings),
        projection_(dims, settings.rank_tolerance) {
    int nx_max = 1, nu_max = 0;
    for (int n : dims.nx) nx_max = std::max(nx_max, n);
    for (int n : dims.nu) nu_max = std::max(nu_max, n);
    ws_.G.setZero(nu_max + nx_max, nx_max);
    ws_.w.setZero(nu_max + nx_max);
    ws_.z.setZero(std::max(nu_max, 1));
    ws_.L.setZero(nu_max + nx_max, std::max(nu_max, 1));
    ws_.ux.setZero(nu_max + nx_max);
    ws_.Pb.setZero(nx_max);
    nx_max_ = nx_max;
    nu_max_ = nu_max;
    ws_.recovery = makeRecoveryScratch();
    for (int k = 0; k < dims.horizon(); ++k) {
      Factor f;
      f.LZ.setZero(dims.nu[k] + dims.nx[k], std::max(dims.nu[k], 1));
      f.k.setZero(dims.nu[k]);
      f.du.setZero(dims.nu[k]);
      factors_.push_back(std::move(f));
    }
  }

  /// Solves @p problem into @p solution (all phases). Returns kSuccess or kRegularized with a
  /// solution; otherwise the solution is zeroed and info() names the failing stage.
  QpStatus solve(const LqProblem& problem, LqSolution* solution) {
    QpStatus s = projectConstraints(problem);
    if (s == QpStatus::kSuccess) s = riccatiRecursion(problem, solution);
    if (hasSolution(s)) {
      const QpStatus regularized = s;
      s = recoverSolution(problem, solution);
      if (s == QpStatus::kSuccess) s = regularized;
    }
    info_.status = s;
    if (!hasSolution(s) && solution != nullptr) solution->setZero();
    return s;
  }

  /// Phase 1: checks dimensions and projects the equalities of every stage.
  QpStatus projectConstraints(const LqProblem& problem) {
    info_ = RiccatiInfo{};
    if (!dimensionsMatch(problem)) return fail(QpStatus::kInvalidDimensions, -1);
    const QpStatus s = projection_.project(problem);
    if (s != QpStatus::kSuccess) return fail(s, projection_.failedStage());
    return QpStatus::kSuccess;
  }

  /// Phase 1 split for callers that project inside their own parallel loop: checkDimensions()
  /// once, then projectStage(problem, k, scratch) for every stage (concurrently for distinct k,
  /// one ProjectionScratch per thread from makeProjectionScratch()), then, if a stage failed,
  /// reportProjectionFailure(status, k) for the first one; otherwise riccatiRecursion().
  QpStatus checkDimensions(const LqProblem& problem) {
    info_ = RiccatiInfo{};
    if (!dimensionsMatch(problem)) return fail(QpStatus::kInvalidDimensions, -1);
    return QpStatus::kSuccess;
  }
  /// Projects stage @p k (see checkDimensions()). Allocation-free.
  QpStatus projectStage(const LqProblem& problem, int k, ProjectionScratch& scratch) {
    return projection_.projectStage(problem.stage(k), k, scratch);
  }
  /// A projection scratch for projectStage() (allocates).
  ProjectionScratch makeProjectionScratch() const { return projection_.makeScratch(); }
  /// Records a failed per-stage projection in info() and returns @p status.
  QpStatus reportProjectionFailure(QpStatus status, int k) { return fail(status, k); }

  /// Phase 2 (after projectConstraints): backward and forward Riccati passes on the projected
  /// problem. Writes solution->P, p, value_constant and dx.
  QpStatus riccatiRecursion(const LqProblem& problem, LqSolution* solution) {
    QpStatus s = beginBackwardPass(problem, solution);
    for (int k = dims_.horizon() - 1; k >= 0 && s == QpStatus::kSuccess; --k) {
      s = backwardStage(k, solution);
    }
    return s == QpStatus::kSuccess ? forwardPass(problem, solution) : s;
  }

  /// Phase 2 split for callers that interleave it with the projection (each backward stage
  /// needs only its own projected stage): beginBackwardPass() (terminal cost), then
  /// backwardStage(k) for k = N-1..0 in this order, each after projectStage(k) has finished (on
  /// any thread, with a happens-before to this one), then forwardPass(). Stops at the first
  /// status other than kSuccess (info() names the stage). Allocation-free.
  QpStatus beginBackwardPass(const LqProblem& problem, LqSolution* solution) {
    if (solution == nullptr || solution->dimensions() != dims_) {
      return fail(QpStatus::kInvalidDimensions, -1);
    }
    info_.num_regularized_stages = 0;
    info_.max_regularization = 0.0;
    const int n_stages = dims_.horizon();
    const LqTerminal& terminal = problem.terminal();
    if (!terminal.Q.allFinite() || !terminal.q.allFinite() || !problem.dx0().allFinite()) {
      return fail(QpStatus::kNumericalFailure, n_stages);
    }
    LqSolution& sol = *solution;
    sol.P[n_stages].triangularView<Eigen::Lower>() = terminal.Q;
    symmetrizeFromLower(sol.P[n_stages]);
    sol.p[n_stages] = terminal.q;
    sol.value_constant[n_stages] = 0.0;
    return QpStatus::kSuccess;
  }
  /// One backward step at stage @p k (see beginBackwardPass()).
  QpStatus backwardStage(int k, LqSolution* solution) {
    const QpStatus s = backwardStep(k, *solution);
    return s == QpStatus::kSuccess ? s : fail(s, k);
  }
  /// The forward pass after the backward pass: writes solution->dx; kRegularized if any input
  /// Hessian needed a shift.
  QpStatus forwardPass(const LqProblem& problem, LqSolution* solution) {
    beginForwardPass(problem, solution);
    for (int k = 0; k < dims_.horizon(); ++k) forwardStage(k, solution);
    return endForwardPass(solution);
  }
  /// forwardPass() split for callers that overlap it with the back-substitution:
  /// beginForwardPass() (dx_0), forwardStage(k) for k = 0..N-1 in this order (dx_{k+1}), then
  /// endForwardPass() (the status). Allocation-free.
  void beginForwardPass(const LqProblem& problem, LqSolution* solution) const {
    solution->dx[0] = problem.dx0();
  }
  void forwardStage(int k, LqSolution* solution) {
    LqSolution& sol = *solution;
    const ProjectedStage& ps = projection_.projected(k);
    Factor& f = factors_[static_cast<std::size_t>(k)];
    const int m = ps.m, nx = ps.nx;
    auto ux = ws_.ux.head(m + nx);
    ux.tail(nx) = sol.dx[k];
    if (m > 0) {
      // du~ = K~ dx + k~ with the panel holding -K~^T.
      auto du = ux.head(m);
      du = f.k.head(m);
      du.noalias() -= f.LZ.block(m, 0, nx, m).transpose() * sol.dx[k];
      f.du.head(m) = du;
    }
    sol.dx[k + 1] = ps.b;
    sol.dx[k + 1].noalias() += ps.BAt.topRows(m + nx).transpose() * ux;
  }
  QpStatus endForwardPass(const LqSolution* solution) {
    const LqSolution& sol = *solution;
    if (!sol.dx[dims_.horizon()].allFinite() || !sol.P[0].allFinite() || !sol.p[0].allFinite()) {
      return fail(QpStatus::kNumericalFailure, 0);
    }
    return info_.num_regularized_stages > 0 ? QpStatus::kRegularized : QpStatus::kSuccess;
  }

  /// Phase 3 (after riccatiRecursion): inputs, gains and feedforward in the original input
  /// space, costates and equality multipliers. Split for callers that recover in their own
  /// parallel loop: recoverStage(k, scratch) after forwardStage(k) and recoverCostate(k + 1)
  /// (and, for k = 0, recoverCostate(0)), concurrently over distinct k with one RecoveryScratch
  /// per thread from makeRecoveryScratch(); e.g. all costates first, then all stages.
  QpStatus recoverSolution(const LqProblem& problem, LqSolution* solution) {
    const int n_stages = dims_.horizon();
    for (int k = 0; k <= n_stages; ++k) recoverCostate(k, solution);
    for (int k = 0; k < n_stages; ++k) {
      const QpStatus s = recoverStage(problem, k, solution, ws_.recovery);
      if (s != QpStatus::kSuccess) return fail(s, k);
    }
    return QpStatus::kSuccess;
  }

  /// Scratch of recoverStage() (allocates).
  struct RecoveryScratch {
    Eigen::VectorXd ux;    // nu + nx
    Eigen::VectorXd vec;   // nu + nx
    Eigen::VectorXd nu_p;  // nu: equality multipliers in the projection's row order
    Eigen::MatrixXd KK;    // nu x nx: gains in rotated coordinates, consumed by the rotation
  };
  RecoveryScratch makeRecoveryScratch() const {
    RecoveryScratch r;
    r.ux.setZero(nu_max_ + nx_max_);
    r.vec.setZero(nu_max_ + nx_max_);
    r.nu_p.setZero(std::max(nu_max_, 1));
    r.KK.setZero(nu_max_, nx_max_);
    return r;
  }

  /// Costate lambda_k = P_k dx_k + p_k (k = 0..N). Allocation-free.
  void recoverCostate(int k, LqSolution* solution) const {
    LqSolution& sol = *solution;
    sol.lambda[k] = sol.p[k];
    sol.lambda[k].noalias() += sol.P[k] * sol.dx[k];
  }

  /// Input, gains (if enabled) and equality multipliers of stage @p k (needs du~_k, which
  /// forwardStage(k) stores, and the costate of k + 1); kNumericalFailure if any of them, or
  /// the costate k + 1 (and 0, for k = 0), is not finite. Reads no other costate.
  /// Allocation-free.
  QpStatus recoverStage(const LqProblem& problem, int k, LqSolution* solution,
                        RecoveryScratch& ws) const {
    LqSolution& sol = *solution;
    const ProjectedStage& ps = projection_.projected(k);
    const LqStage& stage = problem.stage(k);
    const Factor& f = factors_[static_cast<std::size_t>(k)];
    const int nc = ps.nc, m = ps.m, nu = ps.nu;
    sol.nc[k] = nc;
    auto u_rot = ws.ux.head(nu);  // [v1; du~] in rotated coordinates
    u_rot.tail(m) = f.du.head(m);
    if (nc == 0) {
      sol.du[k] = u_rot;
      if (settings_.compute_feedback_gains) projectedGains(k, sol.K[k], sol.k_ff[k]);
      sol.nu[k].setZero();
    } else {
      u_rot.head(nc) = ps.khat.head(nc);
      u_rot.head(nc).noalias() += ps.Khat.topRows(nc) * sol.dx[k];
      if (settings_.compute_feedback_gains) {
        // [Khat; K~] and [khat; k~] in scratch (rotateToOriginal consumes its input).
        auto KK = ws.KK.topLeftCorner(nu, ps.nx);
        KK.topRows(nc) = ps.Khat.topRows(nc);
        auto kk = ws.vec.head(nu);
        kk.head(nc) = ps.khat.head(nc);
        auto K_tilde = KK.bottomRows(m);
        auto k_tilde = kk.tail(m);
        projectedGains(k, K_tilde, k_tilde);
        projection_.rotateToOriginal(k, KK, sol.K[k]);
        projection_.rotateToOriginal(k, kk, sol.k_ff[k]);
      }
      projection_.rotateToOriginal(k, u_rot, sol.du[k]);

      // D_p^T nu_p = -g with g = R du + S dx + r + B^T lambda_{k+1}; in rotated coordinates
      // R_tri nu_p = -(Qu^T g).head(nc) (rows of D in the projection's row order).
      auto g = ws.vec.head(nu);
      g = stage.r;
      g.noalias() += stage.R * sol.du[k];
      if (!ps.s_zero) g.noalias() += stage.S * sol.dx[k];
      g.noalias() += stage.B.transpose() * sol.lambda[k + 1];
      auto nu_p = ws.nu_p.head(nc);
      auto scratch = ws.ux.head(nu);
      projection_.rotatedConstrainedPart(k, g, scratch, nu_p);
      ps.Rtri.topLeftCorner(nc, nc).triangularView<Eigen::Upper>().solveInPlace(nu_p);
      for (int i = 0; i < nc; ++i) sol.nu[k](ps.row_perm(i)) = -nu_p(i);
      sol.nu[k].tail(sol.nu[k].size() - nc).setZero();
    }
    // The costates this stage read (k + 1) or that no other stage reads (0): the check may run
    // while another thread writes lambda[k] (recoverCostate(k) of a concurrent caller).
    const bool finite = sol.du[k].allFinite() && sol.nu[k].allFinite() &&
                        sol.lambda[k + 1].allFinite() && (k > 0 || sol.lambda[0].allFinite());
    return finite ? QpStatus::kSuccess : QpStatus::kNumericalFailure;
  }

  /// Records a failed recoverStage() in info() and returns @p status.
  QpStatus reportRecoveryFailure(QpStatus status, int k) { return fail(status, k); }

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
    RecoveryScratch recovery;  // of the serial recoverSolution()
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

  // K~ (m x nx) into @p K and k~ (m) into @p kff, for stage k.
  template <typename KBlock, typename KffBlock>
  void projectedGains(int k, KBlock&& K, KffBlock&& kff) const {
    const Factor& f = factors_[static_cast<std::size_t>(k)];
    const int m = projection_.projected(k).m, nx = projection_.projected(k).nx;
    K = -f.LZ.block(m, 0, nx, m).transpose();
    kff = f.k.head(m);
  }

  QpStatus backwardStep(int k, LqSolution& sol) {
    const ProjectedStage& ps = projection_.projected(k);
    Workspace& ws = ws_;
    Factor& f = factors_[static_cast<std::size_t>(k)];
    const int m = ps.m, nx = ps.nx, d = m + ps.nx;
    const Eigen::MatrixXd& P_next = sol.P[k + 1];
    const Eigen::VectorXd& p_next = sol.p[k + 1];
    const int n1 = ps.nx_next;

    // W = H + T (T P)^T with T = BA^T as the projection stores it, so that both products have a
    // column-major left factor with contiguous columns (small_kernels.h); G = T P = (P BA)^T.
    // W is formed in two parts: its first m columns [W_uu; W_xu] in the stage's factor panel,
    // W_xx straight into P_k (which is W_xx - Z^T Z).
    using kernels::ld;
    using kernels::Op;
    using kernels::Part;
    const auto T = ps.BAt.topLeftCorner(d, n1);
    const int ldt = ld(ps.BAt), ldh = ld(ps.H);
    auto G = ws.G.topLeftCorner(d, n1);
    kernels::gemmNT<Part::kFull, Op::kAssign>(d, n1, n1, T.data(), ldt, P_next.data(),
                                              ld(P_next), G.data(), ld(ws.G));
    Eigen::MatrixXd& P = sol.P[k];
    kernels::gemmNT<Part::kLower, Op::kAdd>(nx, nx, n1, T.data() + m, ldt, G.data() + m,
                                            ld(ws.G), &ps.H(m, m), ldh, P.data(), ld(P));
    auto Pb = ws.Pb.head(n1);
    Pb = p_next;
    Pb.noalias() += P_next * ps.b;
    auto w = ws.w.head(d);
    w = ps.h.head(d);
    w.noalias() += T * Pb;
    double c = sol.value_constant[k + 1] + ps.c + ps.b.dot(p_next) + 0.5 * ps.b.dot(Pb - p_next);

    auto p = sol.p[k].head(nx);
    if (m > 0) {
      // The panel [W_uu (lower); W_xu] and its left-looking Cholesky: L in W_uu, Z^T =
      // W_xu L^-T below.
      kernels::gemmNT<Part::kLower, Op::kAdd>(d, m, n1, T.data(), ldt, G.data(), ld(ws.G),
                                              ps.H.data(), ldh, f.LZ.data(), ld(f.LZ));
      const QpStatus s = factorInputPanel(f, d, m);
      if (s != QpStatus::kSuccess) return s;
      const auto Zt = f.LZ.block(m, 0, nx, m);
      auto z = ws.z.head(m);
      z = w.head(m);
      f.LZ.topLeftCorner(m, m).triangularView<Eigen::Lower>().solveInPlace(z);
      kernels::gemmNT<Part::kLower, Op::kSubtract>(nx, nx, m, Zt.data(), ld(f.LZ), Zt.data(),
                                                   ld(f.LZ), P.data(), ld(P));
      p = w.tail(nx);
      p.noalias() -= Zt * z;
      c -= 0.5 * z.squaredNorm();
      // The gains: -K~^T = Z^T L^-1 in place of Z^T (no longer needed) and k~ = -L^-T z.
      kernels::solveRightLower(nx, m, f.LZ.data(), ld(f.LZ), f.LZ.data() + m, ld(f.LZ));
      auto kt = f.k.head(m);
      kt = -z;
      f.LZ.topLeftCorner(m, m).triangularView<Eigen::Lower>().transpose().solveInPlace(kt);
    } else {
      p = w;
    }
    symmetrizeFromLower(P);
    sol.value_constant[k] = c;
    return QpStatus::kSuccess;
  }

  // Cholesky of the input panel [W_uu; W_xu] (first m columns of f.LZ, d rows) in place; if
  // W_uu is not positive definite, retries on W_uu + rho I (see the file comment).
  QpStatus factorInputPanel(Factor& f, int d, int m) {
    double* panel = f.LZ.data();
    const int ld = kernels::ld(f.LZ);
    auto backup = ws_.L.topLeftCorner(d, m);
    backup = f.LZ.topLeftCorner(d, m);
    if (kernels::choleskyPanel(d, m, panel, ld)) return QpStatus::kSuccess;
    if (!backup.allFinite()) return QpStatus::kNumericalFailure;
    const double scale = std::max(1.0, backup.diagonal().cwiseAbs().maxCoeff());
    for (double rho = settings_.regularization_initial * scale;
         rho <= settings_.regularization_max * scale; rho *= settings_.regularization_growth) {
      f.LZ.topLeftCorner(d, m) = backup;
      f.LZ.diagonal().head(m).array() += rho;
      if (kernels::choleskyPanel(d, m, panel, ld)) {
        ++info_.num_regularized_stages;
        info_.max_regularization = std::max(info_.max_regularization, rho);
        return QpStatus::kSuccess;
      }
    }
    return QpStatus::kNotPositiveDefinite;
  }

  static void symmetrizeFromLower(Eigen::MatrixXd& P) {
    const Eigen::Index n = P.rows();
    for (Eigen::Index j = 1; j < n; ++j) {
      P.col(j).head(j) = P.row(j).head(j).transpose();
    }
  }

  bool dimensionsMatch(const LqProblem& problem) const {
    if (problem.dimensions() != dims_) return false;
    for (int k = 0; k < dims_.horizon(); ++k) {
      const LqStage& s = problem.stage(k);
      const int nx = dims_.nx[k], nx1 = dims_.nx[k + 1], nu = dims_.nu[k];
      if (s.A.rows() != nx1 || s.A.cols() != nx || s.B.rows() != nx1 || s.B.cols() != nu ||
          s.b.size() != nx1 || s.Q.rows() != nx || s.Q.cols() != nx || s.S.rows() != nu ||
          s.S.cols() != nx || s.R.rows() != nu || s.R.cols() != nu || s.q.size() != nx ||
          s.r.size() != nu) {
        return false;
      }
    }
    const int nxn = dims_.nx.back();
    return problem.terminal().Q.rows() == nxn && problem.terminal().Q.cols() == nxn &&
           problem.terminal().q.size() == nxn && problem.dx0().size() == dims_.nx.front();
  }

  QpStatus fail(QpStatus s, int stage) {
    info_.status = s;
    info_.failed_stage = stage;
    return s;
  }

  LqDimensions dims_;
  RiccatiSettings settings_;
  ConstraintProjection projection_;
  int nx_max_ = 1, nu_max_ = 0;
  Workspace ws_;
  std::vector<Factor> factors_;
  RiccatiInfo info_;
};

}  // namespace legged_nmpc
