// Compiled once in the core: RiccatiSolver is not a template and its phases run once per
// stage (microseconds each), so nothing gains from inlining them into callers.
#include "legged_nmpc/solver/riccati_solver.h"

#include <algorithm>
#include <cmath>

#include "legged_nmpc/solver/small_kernels.h"

namespace legged_nmpc {

RiccatiSolver::RiccatiSolver(const LqDimensions& dims, const RiccatiSettings& settings)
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

QpStatus RiccatiSolver::solve(const LqProblem& problem, LqSolution* solution) {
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

QpStatus RiccatiSolver::projectConstraints(const LqProblem& problem) {
  info_ = RiccatiInfo{};
  if (!dimensionsMatch(problem)) return fail(QpStatus::kInvalidDimensions, -1);
  const QpStatus s = projection_.project(problem);
  if (s != QpStatus::kSuccess) return fail(s, projection_.failedStage());
  return QpStatus::kSuccess;
}

QpStatus RiccatiSolver::checkDimensions(const LqProblem& problem) {
  info_ = RiccatiInfo{};
  if (!dimensionsMatch(problem)) return fail(QpStatus::kInvalidDimensions, -1);
  return QpStatus::kSuccess;
}

QpStatus RiccatiSolver::riccatiRecursion(const LqProblem& problem, LqSolution* solution) {
  QpStatus s = beginBackwardPass(problem, solution);
  for (int k = dims_.horizon() - 1; k >= 0 && s == QpStatus::kSuccess; --k) {
    s = backwardStage(k, solution);
  }
  return s == QpStatus::kSuccess ? forwardPass(problem, solution) : s;
}

QpStatus RiccatiSolver::beginBackwardPass(const LqProblem& problem, LqSolution* solution) {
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

QpStatus RiccatiSolver::backwardStage(int k, LqSolution* solution) {
  const QpStatus s = backwardStep(k, *solution);
  return s == QpStatus::kSuccess ? s : fail(s, k);
}

QpStatus RiccatiSolver::forwardPass(const LqProblem& problem, LqSolution* solution) {
  beginForwardPass(problem, solution);
  for (int k = 0; k < dims_.horizon(); ++k) forwardStage(k, solution);
  return endForwardPass(solution);
}

void RiccatiSolver::forwardStage(int k, LqSolution* solution) {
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

QpStatus RiccatiSolver::endForwardPass(const LqSolution* solution) {
  const LqSolution& sol = *solution;
  if (!sol.dx[dims_.horizon()].allFinite() || !sol.P[0].allFinite() || !sol.p[0].allFinite()) {
    return fail(QpStatus::kNumericalFailure, 0);
  }
  return info_.num_regularized_stages > 0 ? QpStatus::kRegularized : QpStatus::kSuccess;
}

QpStatus RiccatiSolver::recoverSolution(const LqProblem& problem, LqSolution* solution) {
  const int n_stages = dims_.horizon();
  for (int k = 0; k <= n_stages; ++k) recoverCostate(k, solution);
  for (int k = 0; k < n_stages; ++k) {
    const QpStatus s = recoverStage(problem, k, solution, ws_.recovery);
    if (s != QpStatus::kSuccess) return fail(s, k);
  }
  return QpStatus::kSuccess;
}

RiccatiSolver::Stages::RecoveryScratch RiccatiSolver::makeRecoveryScratch() const {
  Stages::RecoveryScratch r;
  r.ux.setZero(nu_max_ + nx_max_);
  r.vec.setZero(nu_max_ + nx_max_);
  r.nu_p.setZero(std::max(nu_max_, 1));
  r.KK.setZero(nu_max_, nx_max_);
  return r;
}

void RiccatiSolver::recoverCostate(int k, LqSolution* solution) const {
  LqSolution& sol = *solution;
  sol.lambda[k] = sol.p[k];
  sol.lambda[k].noalias() += sol.P[k] * sol.dx[k];
}

QpStatus RiccatiSolver::recoverStage(const LqProblem& problem, int k, LqSolution* solution,
                                     Stages::RecoveryScratch& ws) const {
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

// K~ (m x nx) into @p K and k~ (m) into @p kff, for stage k.
template <typename KBlock, typename KffBlock>
void RiccatiSolver::projectedGains(int k, KBlock&& K, KffBlock&& kff) const {
  const Factor& f = factors_[static_cast<std::size_t>(k)];
  const int m = projection_.projected(k).m, nx = projection_.projected(k).nx;
  K = -f.LZ.block(m, 0, nx, m).transpose();
  kff = f.k.head(m);
}

QpStatus RiccatiSolver::backwardStep(int k, LqSolution& sol) {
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
QpStatus RiccatiSolver::factorInputPanel(Factor& f, int d, int m) {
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

void RiccatiSolver::symmetrizeFromLower(Eigen::MatrixXd& P) {
  const Eigen::Index n = P.rows();
  for (Eigen::Index j = 1; j < n; ++j) {
    P.col(j).head(j) = P.row(j).head(j).transpose();
  }
}

bool RiccatiSolver::dimensionsMatch(const LqProblem& problem) const {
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

QpStatus RiccatiSolver::fail(QpStatus s, int stage) {
  info_.status = s;
  info_.failed_stage = stage;
  return s;
}

}  // namespace legged_nmpc
