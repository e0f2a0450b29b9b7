#pragma once
/// @file constraint_projection.h
/// Elimination of the state-input equalities C_k dx + D_k du + e_k = 0 (paper eqs. 24-25).
///
/// Per stage, a Householder QR of D_k^T (nu x nc) gives D_k^T = [Q1 Q2] [R; 0] with [Q1 Q2] = Qu
/// orthogonal (nu x nu), R upper triangular (nc x nc). In rotated input coordinates
/// du = Qu [v1; v2] the constraint reads R^T v1 = -(C dx + e), so
///     v1 = Khat dx + khat,   Khat = -R^-T C (nc x nx),  khat = -R^-T e,
/// and v2 = du~ (m = nu - nc) is free: du = Q2 du~ + Q1 (Khat dx + khat), i.e. eq. (24) with the
/// orthonormal null-space basis P = Q2 of D_k, K = Q1 Khat = -D^+ C and k = -D^+ e.
/// Substituting gives the projected, unconstrained stage (Rhat = Qu^T R Qu, Shat = Qu^T S,
/// rhat = Qu^T r, Bhat = B Qu, split into the nc / m blocks 1 / 2):
///     A~ = A + Bhat1 Khat                 B~ = Bhat2                 b~ = b + Bhat1 khat
///     R~ = Rhat22                         S~ = Shat2 + Rhat21 Khat   r~ = rhat2 + Rhat21 khat
///     Q~ = Q + Khat^T M + M^T Khat,  M = Shat1 + 1/2 Rhat11 Khat
///     q~ = q + Khat^T (Rhat11 khat + rhat1) + Shat1^T khat
///     c~ = 1/2 khat^T Rhat11 khat + rhat1^T khat   (constant cost term)
/// Rotating with an orthogonal Qu keeps the conditioning of the projected Hessian equal to that
/// of R on null(D); no inverse of D D^T is ever formed.
///
/// The projected stage is stored in the layout the Riccati recursion wants: BA = [B~ A~]
/// (nx_{k+1} x (m + nx)), the Hessian H = [R~ S~; S~^T Q~] ((m + nx) x (m + nx), lower triangle
/// valid) and the gradient h = [r~; q~]. Stages without equalities are copied into the same
/// layout, so the recursion has one code path.
///
/// Nothing here allocates after construction.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Householder>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "legged_nmpc/solver/lq_problem.h"
#include "legged_nmpc/solver/qp_status.h"

namespace legged_nmpc {

/// Projected (unconstrained) data of one stage plus everything needed to map back.
struct ProjectedStage {
  /// Allocates for a stage with sizes nx -> nx_next, nu inputs and up to nc_max equalities.
  ProjectedStage(int nx, int nx_next, int nu, int nc_max)
      : nx(nx), nx_next(nx_next), nu(nu), nc_cap(std::min(nc_max, nu)) {
    qr.setZero(nu, nc_cap);
    h_coeffs.setZero(nc_cap);
    Qu.setIdentity(nu, nu);
    V.setZero(nu, nc_cap);
    T.setZero(nc_cap, nc_cap);
    TVt.setZero(nc_cap, nu);
    Khat.setZero(nc_cap, nx);
    khat.setZero(nc_cap);
    BA.setZero(nx_next, nu + nx);
    b.setZero(nx_next);
    H.setZero(nu + nx, nu + nx);
    h.setZero(nu + nx);
    Bhat.setZero(nx_next, nu);
    RQ_S.setZero(nu, nu + nx);
    Rhat_Shat.setZero(nu, nu + nx);
    M.setZero(nc_cap, nx);
    work.setZero(std::max(nu, nx) + 1);
  }

  int nx;       ///< State size of node k.
  int nx_next;  ///< State size of node k+1.
  int nu;       ///< Input size.
  int nc_cap;   ///< min(nc_max, nu): the most equalities a full-rank D can have.
  int nc = 0;   ///< Active equalities of the last projection.
  int m = 0;    ///< Projected input size nu - nc.
  double c = 0.0;  ///< Constant cost term c~ of the projection.

  Eigen::MatrixXd qr;        ///< nu x nc_cap: Householder QR of D^T (R on/above the diagonal).
  Eigen::VectorXd h_coeffs;  ///< nc_cap Householder coefficients.
  Eigen::MatrixXd Qu;        ///< nu x nu orthogonal [Q1 Q2]; Q2 spans null(D).
  Eigen::MatrixXd Khat;      ///< nc_cap x nx: v1 = Khat dx + khat (first nc rows valid).
  Eigen::VectorXd khat;      ///< nc_cap.

  Eigen::MatrixXd BA;  ///< nx_next x (nu + nx): [B~ A~] in its first m + nx columns.
  Eigen::VectorXd b;   ///< nx_next: b~.
  Eigen::MatrixXd H;   ///< (nu + nx)^2: [R~ S~; S~^T Q~] in its leading (m + nx) block (lower).
  Eigen::VectorXd h;   ///< nu + nx: [r~; q~] in its first m + nx entries.

  // Workspace.
  Eigen::MatrixXd Bhat;       ///< nx_next x nu: B Qu.
  Eigen::MatrixXd RQ_S;       ///< nu x (nu + nx): [R Qu, S].
  Eigen::MatrixXd Rhat_Shat;  ///< nu x (nu + nx): Qu^T [R Qu, S] = [Rhat, Shat].
  Eigen::MatrixXd M;          ///< nc_cap x nx.
  Eigen::MatrixXd V;          ///< nu x nc_cap: unit lower trapezoidal Householder vectors.
  Eigen::MatrixXd T;          ///< nc_cap x nc_cap: WY triangular factor, Qu = I - V T V^T.
  Eigen::MatrixXd TVt;        ///< nc_cap x nu: T V^T.
  Eigen::VectorXd work;       ///< max(nu, nx) + 1.
};

/// Projects every stage of an LqProblem; owns the projected stages (preallocated).
class ConstraintProjection {
 public:
  /// Relative threshold on |R_ii| / max_j |R_jj| of the QR of D^T below which D is declared
  /// rank deficient.
  static constexpr double kDefaultRankTolerance = 1e-10;

  /// Allocates for problems of dimensions @p dims.
  explicit ConstraintProjection(const LqDimensions& dims,
                                double rank_tolerance = kDefaultRankTolerance)
      : dims_((dims.validate(), dims)), rank_tolerance_(rank_tolerance) {
    for (int k = 0; k < dims.horizon(); ++k) {
      stages_.emplace_back(dims.nx[k], dims.nx[k + 1], dims.nu[k], dims.nc_max[k]);
    }
  }

  /// Projects stage @p k of @p problem into projected(k). Returns kSuccess,
  /// kRankDeficientConstraints (nc_k > nu_k or D_k rank deficient) or kNumericalFailure
  /// (non-finite data). Allocation-free.
  QpStatus projectStage(const LqStage& stage, int k) {
    ProjectedStage& ps = stages_[static_cast<std::size_t>(k)];
    const int nx = ps.nx, nu = ps.nu;
    const int nc = stage.numConstraints();
    if (!allFinite(stage)) return QpStatus::kNumericalFailure;
    if (nc > nu) return QpStatus::kRankDeficientConstraints;
    const int m = nu - nc;
    ps.nc = nc;
    ps.m = m;
    if (nc == 0) {
      ps.c = 0.0;
      ps.BA.leftCols(nu) = stage.B;
      ps.BA.middleCols(nu, nx) = stage.A;
      ps.b = stage.b;
      ps.H.topLeftCorner(nu, nu).triangularView<Eigen::Lower>() = stage.R;
      ps.H.block(nu, 0, nx, nu) = stage.S.transpose();
      ps.H.block(nu, nu, nx, nx).triangularView<Eigen::Lower>() = stage.Q;
      ps.h.head(nu) = stage.r;
      ps.h.segment(nu, nx) = stage.q;
      return QpStatus::kSuccess;
    }

    // Householder QR of D^T, unpivoted: rank(D) < nc  <=>  some R_ii = 0 (R triangular).
    auto qr = ps.qr.leftCols(nc);
    qr = stage.D().transpose();
    for (int j = 0; j < nc; ++j) {
      double beta = 0.0;
      qr.col(j).tail(nu - j).makeHouseholderInPlace(ps.h_coeffs(j), beta);
      qr(j, j) = beta;
      if (j + 1 < nc) {
        qr.bottomRightCorner(nu - j, nc - j - 1)
            .applyHouseholderOnTheLeft(qr.col(j).tail(nu - j - 1), ps.h_coeffs(j),
                                       ps.work.data());
      }
    }
    const double r_max = qr.diagonal().cwiseAbs().maxCoeff();
    const double r_min = qr.diagonal().cwiseAbs().minCoeff();
    if (!(r_min > rank_tolerance_ * r_max)) return QpStatus::kRankDeficientConstraints;

    // Qu = H_0 ... H_{nc-1} = I - V T V^T (compact WY form: V unit lower trapezoidal holds the
    // Householder vectors, T upper triangular). Two small GEMMs instead of nc rank-1 updates.
    auto V = ps.V.leftCols(nc);
    V.triangularView<Eigen::StrictlyUpper>().setZero();
    V.triangularView<Eigen::StrictlyLower>() = qr.triangularView<Eigen::StrictlyLower>();
    V.diagonal().setOnes();
    auto T = ps.T.topLeftCorner(nc, nc);
    T.setZero();
    for (int j = 0; j < nc; ++j) {
      const double tau = ps.h_coeffs(j);
      T(j, j) = tau;
      if (j > 0 && tau != 0.0) {
        // T(0:j, j) = -tau T(0:j, 0:j) V(:, 0:j)^T v_j   (v_j is zero above row j)
        auto w = ps.work.head(j);
        w.noalias() = V.bottomLeftCorner(nu - j, j).transpose() * V.col(j).tail(nu - j);
        auto t = T.col(j).head(j);
        t.noalias() = T.topLeftCorner(j, j).triangularView<Eigen::Upper>() * w;
        t *= -tau;
      }
    }
    auto TVt = ps.TVt.topRows(nc);
    TVt.noalias() = T.triangularView<Eigen::Upper>() * V.transpose();
    ps.Qu.setIdentity();
    ps.Qu.noalias() -= V * TVt;

    // [Khat khat] = -R^-T [C e].
    auto Khat = ps.Khat.topRows(nc);
    auto khat = ps.khat.head(nc);
    const auto Rt = qr.topRows(nc).transpose().triangularView<Eigen::Lower>();
    Khat = -stage.C();
    khat = -stage.e();
    Rt.solveInPlace(Khat);
    Rt.solveInPlace(khat);

    // Rotated input data: [Rhat Shat] = Qu^T [R Qu, S], Bhat = B Qu, rhat = Qu^T r.
    ps.RQ_S.leftCols(nu).noalias() = stage.R * ps.Qu;
    ps.RQ_S.rightCols(nx) = stage.S;
    ps.Rhat_Shat.noalias() = ps.Qu.transpose() * ps.RQ_S;
    ps.Bhat.noalias() = stage.B * ps.Qu;
    auto rhat = ps.work.head(nu);
    rhat.noalias() = ps.Qu.transpose() * stage.r;
    const auto Rhat11 = ps.Rhat_Shat.topLeftCorner(nc, nc);
    const auto Rhat21 = ps.Rhat_Shat.block(nc, 0, m, nc);
    const auto Rhat22 = ps.Rhat_Shat.block(nc, nc, m, m);
    const auto Shat1 = ps.Rhat_Shat.block(0, nu, nc, nx);
    const auto Shat2 = ps.Rhat_Shat.block(nc, nu, m, nx);
    const auto Bhat1 = ps.Bhat.leftCols(nc);

    // Dynamics: [B~ A~], b~.
    ps.BA.leftCols(m) = ps.Bhat.rightCols(m);
    auto At = ps.BA.middleCols(m, nx);
    At = stage.A;
    At.noalias() += Bhat1 * Khat;
    ps.b = stage.b;
    ps.b.noalias() += Bhat1 * khat;

    // Cost. H = [R~ S~; S~^T Q~] (lower), h = [r~; q~].
    ps.H.topLeftCorner(m, m).triangularView<Eigen::Lower>() = Rhat22;
    auto St_T = ps.H.block(m, 0, nx, m);  // S~^T
    St_T = Shat2.transpose();
    St_T.noalias() += Khat.transpose() * Rhat21.transpose();
    auto M = ps.M.topRows(nc);
    M.noalias() = Rhat11 * Khat;  // (no scalar factor inside the product: for nc = 1 Eigen's
    M = Shat1 + 0.5 * M;          //  gemv path would copy a scaled operand to the heap)
    auto Qt = ps.H.block(m, m, nx, nx);
    Qt.triangularView<Eigen::Lower>() = stage.Q;
    Qt.triangularView<Eigen::Lower>() += Khat.transpose() * M;
    Qt.triangularView<Eigen::Lower>() += M.transpose() * Khat;

    auto rt = ps.h.head(m);
    rt = rhat.tail(m);
    rt.noalias() += Rhat21 * khat;
    auto Rk_r = ps.work.segment(0, nc);  // reuses rhat's first nc entries after rhat1 is read
    const double c_lin = rhat.head(nc).dot(khat);
    Rk_r.noalias() += Rhat11 * khat;     // = rhat1 + Rhat11 khat
    auto qt = ps.h.segment(m, nx);
    qt = stage.q;
    qt.noalias() += Khat.transpose() * Rk_r;
    qt.noalias() += Shat1.transpose() * khat;
    // c~ = 1/2 khat^T Rhat11 khat + rhat1^T khat = 1/2 khat^T (Rk_r + rhat1).
    ps.c = 0.5 * (khat.dot(Rk_r) + c_lin);
    return QpStatus::kSuccess;
  }

  /// Projects all stages; on failure returns the status and sets failedStage().
  QpStatus project(const LqProblem& problem) {
    failed_stage_ = -1;
    for (int k = 0; k < problem.horizon(); ++k) {
      const QpStatus s = projectStage(problem.stage(k), k);
      if (s != QpStatus::kSuccess) {
        failed_stage_ = k;
        return s;
      }
    }
    return QpStatus::kSuccess;
  }

  /// Projected stage k (valid after project()).
  const ProjectedStage& projected(int k) const { return stages_[static_cast<std::size_t>(k)]; }
  /// Stage at which the last project() failed, or -1.
  int failedStage() const { return failed_stage_; }
  /// Dimensions this projection was allocated for.
  const LqDimensions& dimensions() const { return dims_; }

  /// du = Qu [Khat dx + khat; du~] (nu_k). @p dx: nx_k, @p du_tilde: m_k, @p du: nu_k output.
  /// Uses @p work (nu_k entries) as scratch.
  template <typename Dx, typename Dut, typename Du, typename Work>
  void recoverInput(int k, const Eigen::MatrixBase<Dx>& dx, const Eigen::MatrixBase<Dut>& du_tilde,
                    Eigen::MatrixBase<Du>& du, Eigen::MatrixBase<Work>& work) const {
    const ProjectedStage& ps = projected(k);
    if (ps.nc == 0) {
      du = du_tilde;
      return;
    }
    work.head(ps.nc) = ps.khat.head(ps.nc);
    work.head(ps.nc).noalias() += ps.Khat.topRows(ps.nc) * dx;
    work.segment(ps.nc, ps.m) = du_tilde;
    du.noalias() = ps.Qu * work.head(ps.nu);
  }

 private:
  // NaN and Inf propagate through a sum, so one (vectorized) sum per matrix detects them at a
  // quarter of the cost of an element-wise allFinite(). Finite data whose sum overflows (entries
  // ~1e300) is reported as well, which is the right answer for a QP too.
  static bool allFinite(const LqStage& s) {
    const double sum = s.A.sum() + s.B.sum() + s.b.sum() + s.Q.sum() + s.S.sum() + s.R.sum() +
                       s.q.sum() + s.r.sum() + s.C().sum() + s.D().sum() + s.e().sum();
    return std::isfinite(sum);
  }

  LqDimensions dims_;
  double rank_tolerance_;
  std::vector<ProjectedStage> stages_;
  int failed_stage_ = -1;
};

}  // namespace legged_nmpc
