#pragma once
/// @file constraint_projection.h
/// Elimination of the state-input equalities C_k dx + D_k du + e_k = 0 (paper eqs. 24-25).
///
/// Per stage, an orthogonal Qu (nu x nu) with D_p Qu = [R^T 0] (R upper triangular nc x nc,
/// D_p = D_k with its rows reordered, see "Structure" below) splits the rotated input
/// du = Qu [v1; v2]. The constraint reads R^T v1 = -(C_p dx + e_p), so
///     v1 = Khat dx + khat,   Khat = -R^-T C_p (nc x nx),  khat = -R^-T e_p,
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
/// Structure. The equalities of a legged robot are sparse in a known way: a swing foot's
/// "force = 0" rows are unit rows of D (one non-zero, on one input), and the foot-velocity rows
/// touch the joint velocities only, never the contact forces. A dense QR of D^T and dense
/// products with a dense Qu would waste most of their flops on that structure, so each stage
/// detects it (exact zeros only; any D is handled correctly, dense ones just gain nothing):
///   - selection rows: rows of D with exactly one non-zero D_ij whose column j no earlier
///     selection row took (the "S" inputs, ns of them);
///   - general rows: the other ng = nc - ns rows; their support "G" is the set of columns outside
///     S where any of them is non-zero (nG columns); the remaining "O" inputs (no of them) appear
///     in no constraint except through S.
/// In the input order [S | G | O] (permutation col_perm) and with the selection rows first
/// (row order row_perm), Qu = blockdiag(I_ns, QG, I_no) where QG (nG x nG) comes from a
/// Householder QR of the general rows restricted to G, DG^T = QG [RG; 0], and
///     R = [diag(d_S)  X ; 0  RG],   X(a, b) = D(general row b, S column a).
/// The rotated coordinates are w = [S | G1 | G2 | O]: the constrained v1 = [S; G1] (nc), the
/// free du~ = [G2; O] (m). Every product with Qu becomes a gather plus one small dense product
/// with QG. A selected input is then du_j = (Khat_S dx + khat_S) exactly, so for "f = 0" rows
/// with C = 0 the step on f is exactly -f (a swing force that is zero stays exactly zero).
///
/// The projected stage is stored in the layout the Riccati recursion wants: BAt = [B~ A~]^T
/// ((m + nx) x nx_{k+1}: the left factor of its products, with contiguous columns, so the
/// serial backward pass does not transpose it), the Hessian H = [R~ S~; S~^T Q~]
/// ((m + nx) x (m + nx), lower triangle valid) and the gradient h = [r~; q~]. Stages without equalities are copied into the same
/// layout, so the recursion has one code path.
///
/// Non-finite data is not searched for here (that would cost as much as a tenth of the
/// projection): NaN and Inf propagate through every product into the projected stage, and the
/// Riccati solver checks its outputs; a non-finite D is caught by the rank test.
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
#include "legged_nmpc/solver/small_kernels.h"

namespace legged_nmpc {

/// Projected (unconstrained) data of one stage plus everything needed to map back.
struct ProjectedStage {
  /// Allocates for a stage with sizes nx -> nx_next, nu inputs and up to nc_max equalities.
  ProjectedStage(int nx, int nx_next, int nu, int nc_max)
      : nx(nx), nx_next(nx_next), nu(nu), nc_cap(std::min(nc_max, nu)) {
    col_perm.setZero(nu);
    run_dst.setZero(nu + 1);
    run_src.setZero(nu + 1);
    row_count.setZero(std::max(nc_max, 1));
    row_col.setZero(std::max(nc_max, 1));
    row_perm.setZero(std::max(nc_max, 1));
    row_general.setZero(std::max(nc_max, 1));
    col_class.setZero(nu);
    qr.setZero(nu, nc_cap);
    h_coeffs.setZero(nc_cap);
    Rtri.setZero(nc_cap, nc_cap);
    QG.setIdentity(nu, nu);
    Khat.setZero(nc_cap, nx);
    khat.setZero(nc_cap);
    BAt.setZero(nu + nx, nx_next);
    b.setZero(nx_next);
    H.setZero(nu + nx, nu + nx);
    h.setZero(nu + nx);
  }

  int nx;       ///< State size of node k.
  int nx_next;  ///< State size of node k+1.
  int nu;       ///< Input size.
  int nc_cap;   ///< min(nc_max, nu): the most equalities a full-rank D can have.
  int nc = 0;   ///< Active equalities of the last projection.
  int m = 0;    ///< Projected input size nu - nc.
  int ns = 0;   ///< Selection rows (= selected inputs S).
  int nG = 0;   ///< Support columns G of the general rows (ng = nc - ns rows).
  int khat_zero_rows = 0;  ///< Leading rows of Khat that are exactly zero (<= ns).
  bool s_zero = false;     ///< The stage's S is exactly zero (no state-input cost terms).
  double c = 0.0;  ///< Constant cost term c~ of the projection.

  Eigen::VectorXi col_perm;     ///< nu: rotated-order position i -> original input [S | G | O].
  /// col_perm as runs of consecutive inputs: run r maps positions run_dst(r) .. run_dst(r+1)-1
  /// to inputs run_src(r) .. (num_runs runs; a trot stage has 4). Lets every gather and
  /// scatter be a handful of block copies instead of element-wise indexed loads.
  Eigen::VectorXi run_dst, run_src;
  int num_runs = 0;
  Eigen::VectorXi row_count;    ///< scratch: non-zeros per row of D (capped at 2).
  Eigen::VectorXi row_col;      ///< scratch: column of the last non-zero per row of D.
  Eigen::VectorXi row_perm;     ///< nc: permuted row i -> original row of D [selection | general].
  Eigen::VectorXi row_general;  ///< scratch: general rows in original order.
  Eigen::VectorXi col_class;    ///< scratch: 0 unclassified, 1 selected, 2 support G.
  Eigen::MatrixXd qr;           ///< nG x ng in its top-left: Householder QR of DG^T.
  Eigen::VectorXd h_coeffs;     ///< ng Householder coefficients.
  Eigen::MatrixXd Rtri;         ///< nc x nc upper triangular R (file comment).
  Eigen::MatrixXd QG;           ///< nG x nG orthogonal block of Qu in its top-left.
  Eigen::MatrixXd Khat;         ///< nc_cap x nx: v1 = Khat dx + khat (first nc rows valid).
  Eigen::VectorXd khat;         ///< nc_cap.

  Eigen::MatrixXd BAt;  ///< (nu + nx) x nx_next: [B~ A~]^T in its first m + nx rows.
  Eigen::VectorXd b;   ///< nx_next: b~.
  Eigen::MatrixXd H;   ///< (nu + nx)^2: [R~ S~; S~^T Q~] in its leading (m + nx) block (lower).
  Eigen::VectorXd h;   ///< nu + nx: [r~; q~] in its first m + nx entries.
};

/// Workspace of one projectStage() call, shared by all stages (sized for the largest): keeping
/// it out of the per-stage data keeps it in cache; per-stage copies made the projection
/// memory-bound.
struct ProjectionScratch {
  /// Allocates for stages of at most @p nx states, @p nx_next next states, @p nu inputs and
  /// @p nc_cap equalities.
  ProjectionScratch(int nx, int nx_next, int nu, int nc_cap) {
    Bhat.setZero(nx_next, nu);
    BhatG.setZero(nx_next, nu);
    RQ_S.setZero(nu, nu + nx);
    Rhat_Shat.setZero(nu, nu + nx);
    M.setZero(nc_cap, nx);
    N.setZero(nx, nx);
    QGt.setZero(nu, nu);
    KzT.setZero(nx, std::max(nc_cap, 1));
    work.setZero(std::max(nu, nx) + 1);
  }
  Eigen::MatrixXd Bhat;       ///< nx_next x nu: B Qu (rotated order).
  Eigen::MatrixXd BhatG;      ///< nx_next x nG: the G columns of B Qu before they go to Bhat.
  Eigen::MatrixXd RQ_S;       ///< nu x (nu + nx): [R Qu, S] with rows in [S | G | O] order.
  Eigen::MatrixXd Rhat_Shat;  ///< nu x (nu + nx): Qu^T [R Qu, S] = [Rhat, Shat].
  Eigen::MatrixXd M;          ///< nc x nx: Mz.
  Eigen::MatrixXd N;          ///< nx x nx: Kz^T Mz.
  Eigen::MatrixXd QGt;        ///< nG x nG: QG^T (a left factor with contiguous columns).
  Eigen::MatrixXd KzT;        ///< nx x nz: Kz^T (likewise).
  Eigen::VectorXd work;       ///< max(nu, nx) + 1.
};

/// Projects every stage of an LqProblem; owns the projected stages (preallocated).
class ConstraintProjection {
 public:
  /// Relative threshold on |R_ii| / max_j |R_jj| of the triangular factor R below which D is
  /// declared rank deficient.
  static constexpr double kDefaultRankTolerance = 1e-10;

  /// Allocates for problems of dimensions @p dims.
  explicit ConstraintProjection(const LqDimensions& dims,
                                double rank_tolerance = kDefaultRankTolerance)
      : dims_((dims.validate(), dims)),
        rank_tolerance_(rank_tolerance),
        scratch_(makeScratch()) {
    for (int k = 0; k < dims.horizon(); ++k) {
      stages_.emplace_back(dims.nx[k], dims.nx[k + 1], dims.nu[k], dims.nc_max[k]);
    }
  }

  /// Projects stage @p k of @p problem into projected(k) using the projection's own scratch
  /// (not thread-safe; see the overload with a caller's scratch). Returns kSuccess,
  /// kRankDeficientConstraints (nc_k > nu_k or D_k rank deficient) or kNumericalFailure
  /// (non-finite D; other non-finite data propagates to the outputs, see file comment).
  /// Allocation-free.
  QpStatus projectStage(const LqStage& stage, int k) { return projectStage(stage, k, scratch_); }

  /// The same with a caller-owned @p sc (from makeScratch()): calls for distinct stages k with
  /// distinct scratch objects may run concurrently (each writes only projected(k) and @p sc).
  QpStatus projectStage(const LqStage& stage, int k, ProjectionScratch& sc) {
    using kernels::ld;
    using kernels::Op;
    using kernels::Part;
    ProjectedStage& ps = stages_[static_cast<std::size_t>(k)];
    const int nx = ps.nx, nu = ps.nu;
    const int nc = stage.numConstraints();
    if (nc > nu) return QpStatus::kRankDeficientConstraints;
    const int m = nu - nc;
    ps.nc = nc;
    ps.m = m;
    if (nc == 0) {
      ps.ns = ps.nG = 0;
      ps.s_zero = false;  // not used without equalities: S is copied as it is
      ps.c = 0.0;
      ps.BAt.topRows(nu) = stage.B.transpose();
      ps.BAt.middleRows(nu, nx) = stage.A.transpose();
      ps.b = stage.b;
      ps.H.topLeftCorner(nu, nu).triangularView<Eigen::Lower>() = stage.R;
      ps.H.block(nu, 0, nx, nu) = stage.S.transpose();
      ps.H.block(nu, nu, nx, nx).triangularView<Eigen::Lower>() = stage.Q;
      ps.h.head(nu) = stage.r;
      ps.h.segment(nu, nx) = stage.q;
      return QpStatus::kSuccess;
    }
    if (!classify(stage, ps)) return QpStatus::kRankDeficientConstraints;
    const int ns = ps.ns, nG = ps.nG;
    auto rhat = sc.work.head(nu);
    auto Bhat = sc.Bhat.topLeftCorner(ps.nx_next, nu);
    auto RQ_S = sc.RQ_S.topLeftCorner(nu, nu + nx);
    auto Rhat_Shat = sc.Rhat_Shat.topLeftCorner(nu, nu + nx);
    const QpStatus factored = factorGeneralRows(stage, ps);
    if (factored != QpStatus::kSuccess) return factored;

    // [Khat khat] = -R^-T [C_p e_p] (rows in row_perm order). R^T = [diag(d) 0; X^T RG^T] is
    // solved by blocks: the selection rows are a scaling, the general rows a triangular solve
    // of size ng after eliminating X^T (skipped when the selection rows of Khat are zero).
    auto Khat = ps.Khat.topRows(nc);
    auto khat = ps.khat.head(nc);
    ps.khat_zero_rows = 0;
    for (int a = 0; a < ns; ++a) {
      const int row = ps.row_perm(a);
      const double d = ps.Rtri(a, a);
      Khat.row(a) = stage.C().row(row) / (-d);
      khat(a) = -stage.e()(row) / d;
      // Leading zero rows of Khat: exactly zero when C_S is (for a swing force, C = 0).
      if (ps.khat_zero_rows == a && Khat.row(a).isZero(0.0)) ++ps.khat_zero_rows;
    }
    // The rows z0..nc-1 of Khat that can be non-zero (see below) are formed transposed, as the
    // columns of Kz^T (nx x nz), which the products below want as a left factor anyway: the
    // general rows' triangular solve then runs down contiguous columns (kernels) instead of
    // through Eigen's blocked solver.
    const int ng = nc - ns, z0 = ps.khat_zero_rows, nz = nc - z0;
    auto KzT = sc.KzT.topLeftCorner(ps.nx, nz);
    KzT.leftCols(ns - z0) = Khat.middleRows(z0, ns - z0).transpose();
    if (ng > 0) {
      auto KgT = KzT.rightCols(ng);
      auto kg = khat.tail(ng);
      for (int b = 0; b < ng; ++b) {
        const int row = ps.row_perm(ns + b);
        KgT.col(b) = -stage.C().row(row).transpose();
        kg(b) = -stage.e()(row);
      }
      // Kg^T = (-C_g^T - Khat_S^T X) RG^-1, kg = RG^-T (-e_g - X^T khat_S).
      const auto R = ps.Rtri.topLeftCorner(nc, nc);
      const auto Xt = R.topRightCorner(ns, ng).transpose();
      if (z0 < ns) KgT.noalias() -= KzT.leftCols(ns - z0) * R.block(z0, ns, ns - z0, ng);
      if (ns > 0) kg.noalias() -= Xt * khat.head(ns);
      kernels::solveRightUpper(ps.nx, ng, &ps.Rtri(ns, ns), ld(ps.Rtri), KgT.data(),
                               ld(sc.KzT));
      R.bottomRightCorner(ng, ng).transpose().triangularView<Eigen::Lower>().solveInPlace(kg);
      Khat.bottomRows(ng) = KgT.transpose();
    }

    // Rotated input data in the order w = [S | G1 | G2 | O]: gathers by col_perm plus products
    // with the nG x nG block QG. [Rhat Shat] = Qu^T [R Qu, S], Bhat = B Qu, rhat = Qu^T r.
    // A zero S (the locomotion costs have no state-input terms) is not gathered or rotated:
    // only the first `width` columns of [R Qu, S] are formed.
    ps.s_zero = isZero(stage.S);
    const int width = ps.s_zero ? nu : nu + nx;
    for (int a = 0; a < ps.num_runs; ++a) {
      const int da = ps.run_dst(a), sa = ps.run_src(a), la = ps.run_dst(a + 1) - da;
      Bhat.middleCols(da, la) = stage.B.middleCols(sa, la);
      if (!ps.s_zero) RQ_S.block(da, nu, la, nx) = stage.S.middleRows(sa, la);
      rhat.segment(da, la) = stage.r.segment(sa, la);
      for (int b = 0; b < ps.num_runs; ++b) {
        const int db = ps.run_dst(b), sb = ps.run_src(b), lb = ps.run_dst(b + 1) - db;
        RQ_S.block(da, db, la, lb) = stage.R.block(sa, sb, la, lb);
      }
    }
    if (nG == 0) Rhat_Shat.leftCols(width) = RQ_S.leftCols(width);
    if (nG > 0) {
      const auto QG = ps.QG.topLeftCorner(nG, nG);
      const int ldq = ld(ps.QG), ldrq = ld(sc.RQ_S), ldrs = ld(sc.Rhat_Shat);
      // Column blocks of R Qu and B Qu (scratch: Rhat_Shat is fully rewritten below).
      auto tmp_r = Rhat_Shat.leftCols(nG);
      kernels::gemmNN<Part::kFull, Op::kAssign>(nu, nG, nG, &RQ_S(0, ns), ldrq, QG.data(), ldq,
                                                tmp_r.data(), ldrs);
      RQ_S.middleCols(ns, nG) = tmp_r;
      auto tmp_b = sc.BhatG.topLeftCorner(ps.nx_next, nG);
      kernels::gemmNN<Part::kFull, Op::kAssign>(ps.nx_next, nG, nG, &Bhat(0, ns), ld(sc.Bhat),
                                                QG.data(), ldq, tmp_b.data(), ld(sc.BhatG));
      Bhat.middleCols(ns, nG) = tmp_b;
      Rhat_Shat.topLeftCorner(ns, width) = RQ_S.topLeftCorner(ns, width);
      auto QGt = sc.QGt.topLeftCorner(nG, nG);
      QGt = QG.transpose();
      kernels::gemmNN<Part::kFull, Op::kAssign>(nG, width, nG, QGt.data(), ld(sc.QGt),
                                                &RQ_S(ns, 0), ldrq, &Rhat_Shat(ns, 0), ldrs);
      Rhat_Shat.bottomLeftCorner(nu - ns - nG, width) =
          RQ_S.bottomLeftCorner(nu - ns - nG, width);
      rotateTransposeInPlace(ps, rhat);
    }
    const auto Rhat11 = Rhat_Shat.topLeftCorner(nc, nc);
    const auto Rhat21 = Rhat_Shat.block(nc, 0, m, nc);
    const auto Rhat22 = Rhat_Shat.block(nc, nc, m, m);
    const auto Shat1 = Rhat_Shat.block(0, nu, nc, nx);
    const auto Shat2 = Rhat_Shat.block(nc, nu, m, nx);
    const auto Bhat1 = Bhat.leftCols(nc);
    // Rows z0..nc-1 of Khat are the only ones that can be non-zero: a selection row with C = 0
    // (a swing force) fixes its input to a constant, so its Khat row vanishes and every matrix
    // product below shrinks to the nz = nc - z0 remaining rows (8 of 14 in a trot stage).
    const int ldk = ld(ps.Khat), ldkt = ld(sc.KzT), ldrs = ld(sc.Rhat_Shat), ldh = ld(ps.H);

    // Dynamics: [B~ A~]^T, b~ (A~^T = A^T + Kz^T Bhat1_z^T).
    ps.BAt.topRows(m) = Bhat.rightCols(m).transpose();
    auto AtT = ps.BAt.middleRows(m, nx);
    AtT = stage.A.transpose();
    kernels::gemmNT<Part::kFull, Op::kAdd>(nx, ps.nx_next, nz, KzT.data(), ldkt, &Bhat(0, z0),
                                           ld(sc.Bhat), AtT.data(), ld(ps.BAt));
    ps.b = stage.b;
    ps.b.noalias() += Bhat1 * khat;

    // Cost. H = [R~ S~; S~^T Q~] (lower), h = [r~; q~].
    ps.H.topLeftCorner(m, m).triangularView<Eigen::Lower>() = Rhat22;
    auto St_T = ps.H.block(m, 0, nx, m);  // S~^T = Shat2^T + Kz^T Rhat21_z^T
    if (ps.s_zero) {
      St_T.setZero();
    } else {
      St_T = Shat2.transpose();
    }
    kernels::gemmNT<Part::kFull, Op::kAdd>(nx, m, nz, KzT.data(), ldkt, &Rhat_Shat(nc, z0), ldrs,
                                           St_T.data(), ldh);
    // Q~ = Q + Kz^T Mz + Mz^T Kz with Mz = Shat1_z + 1/2 Rhat11_zz Kz: one full nx x nx product
    // N = Kz^T Mz (faster than two triangular products), then the lower triangle of N + N^T.
    auto Mz = sc.M.topLeftCorner(nz, nx);
    kernels::gemmNN<Part::kFull, Op::kAssign>(nz, nx, nz, &Rhat_Shat(z0, z0), ldrs,
                                              &ps.Khat(z0, 0), ldk, Mz.data(), ld(sc.M));
    if (ps.s_zero) {
      Mz *= 0.5;
    } else {
      Mz = Shat1.bottomRows(nz) + 0.5 * Mz;
    }
    auto Qt = ps.H.block(m, m, nx, nx);
    auto N = sc.N.topLeftCorner(nx, nx);
    if (nz > 0) {
      kernels::gemmNN<Part::kFull, Op::kAssign>(nx, nx, nz, KzT.data(), ldkt, Mz.data(),
                                                ld(sc.M), N.data(), ld(sc.N));
      Qt.triangularView<Eigen::Lower>() = stage.Q + N + N.transpose();
    } else {
      Qt.triangularView<Eigen::Lower>() = stage.Q;
    }

    auto rt = ps.h.head(m);
    rt = rhat.tail(m);
    rt.noalias() += Rhat21 * khat;
    auto Rk_r = sc.work.segment(0, nc);  // reuses rhat's first nc entries after rhat1 is read
    const double c_lin = rhat.head(nc).dot(khat);
    Rk_r.noalias() += Rhat11 * khat;     // = rhat1 + Rhat11 khat
    auto qt = ps.h.segment(m, nx);
    qt = stage.q;
    qt.noalias() += KzT * Rk_r.tail(nz);
    if (!ps.s_zero) qt.noalias() += Shat1.transpose() * khat;
    // c~ = 1/2 khat^T Rhat11 khat + rhat1^T khat = 1/2 khat^T (Rk_r + rhat1).
    ps.c = 0.5 * (khat.dot(Rk_r) + c_lin);
    return QpStatus::kSuccess;
  }

  /// A scratch sized for every stage of this projection (allocates; one per thread).
  ProjectionScratch makeScratch() const {
    return ProjectionScratch(maxOf(dims_.nx), maxOf(dims_.nx), maxOf(dims_.nu),
                             std::min(maxOf(dims_.nc_max), maxOf(dims_.nu)));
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

  /// x = Qu w for a rotated-order vector @p w (nu_k), in place: on return @p w is overwritten
  /// (scratch) and @p x (nu_k, original input order) holds the result.
  template <typename W, typename X>
  void rotateToOriginal(int k, Eigen::MatrixBase<W>& w, Eigen::MatrixBase<X>& x) const {
    const ProjectedStage& ps = projected(k);
    if (ps.nc == 0) {
      x = w;
      return;
    }
    if (ps.nG > 0) {
      // x's rows are free scratch here: the scatter below overwrites all of them.
      auto wg = w.middleRows(ps.ns, ps.nG);
      auto tmp = x.topRows(ps.nG);
      if (W::ColsAtCompileTime == 1) {
        tmp.noalias() = ps.QG.topLeftCorner(ps.nG, ps.nG) * wg;
      } else {  // gains (nu x nx): the register-blocked product, not Eigen's packed one
        kernels::gemmNN<kernels::Part::kFull, kernels::Op::kAssign>(
            ps.nG, static_cast<int>(w.cols()), ps.nG, ps.QG.data(), kernels::ld(ps.QG),
            wg.derived().data(), kernels::ld(wg), tmp.derived().data(), kernels::ld(tmp));
      }
      wg = tmp;
    }
    for (int a = 0; a < ps.num_runs; ++a) {
      const int da = ps.run_dst(a), la = ps.run_dst(a + 1) - da;
      x.middleRows(ps.run_src(a), la) = w.middleRows(da, la);
    }
  }

  /// y = (Qu^T g).head(nc_k): the constrained rotated components of an original-order vector
  /// @p g (nu_k). @p work holds nu_k scratch entries; @p y gets nc_k entries.
  template <typename G, typename Work, typename Y>
  void rotatedConstrainedPart(int k, const Eigen::MatrixBase<G>& g, Eigen::MatrixBase<Work>& work,
                              Eigen::MatrixBase<Y>& y) const {
    const ProjectedStage& ps = projected(k);
    auto gw = work.head(ps.nu);
    for (int a = 0; a < ps.num_runs; ++a) {
      const int da = ps.run_dst(a), la = ps.run_dst(a + 1) - da;
      gw.segment(da, la) = g.segment(ps.run_src(a), la);
    }
    if (ps.nG > 0) {
      const int ng = ps.nc - ps.ns;
      y.segment(ps.ns, ng).noalias() =
          ps.QG.topLeftCorner(ps.nG, ps.nG).leftCols(ng).transpose() * gw.segment(ps.ns, ps.nG);
    }
    y.head(ps.ns) = gw.head(ps.ns);
  }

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
    auto w = work.head(ps.nu);
    w.head(ps.nc) = ps.khat.head(ps.nc);
    w.head(ps.nc).noalias() += ps.Khat.topRows(ps.nc) * dx;
    w.segment(ps.nc, ps.m) = du_tilde;
    rotateToOriginal(k, w, du);
  }

  /// The full orthogonal Qu of stage k (original input order x rotated order). Allocates: for
  /// tests and inspection, not for the solve.
  Eigen::MatrixXd rotationMatrix(int k) const {
    const ProjectedStage& ps = projected(k);
    Eigen::MatrixXd w = Eigen::MatrixXd::Identity(ps.nu, ps.nu);
    Eigen::MatrixXd q(ps.nu, ps.nu);
    rotateToOriginal(k, w, q);
    return q;
  }

 private:
  // Splits the rows of D into selection and general rows and the inputs into [S | G | O]
  // (file comment). Returns false if the general rows outnumber their support (rank deficient).
  static bool classify(const LqStage& stage, ProjectedStage& ps) {
    const int nu = ps.nu, nc = ps.nc;
    const auto D = stage.D();
    // Non-zeros per row, column by column (D is column-major).
    auto count = ps.row_count.head(nc);
    auto last = ps.row_col.head(nc);
    count.setZero();
    for (int j = 0; j < nu; ++j) {
      for (int i = 0; i < nc; ++i) {
        if (D(i, j) != 0.0) {
          count(i) = std::min(count(i) + 1, 2);
          last(i) = j;
        }
      }
    }
    ps.col_class.setZero();
    int ns = 0, ng = 0;
    for (int i = 0; i < nc; ++i) {
      if (count(i) == 1 && ps.col_class(last(i)) == 0) {
        ps.col_class(last(i)) = 1;
        ps.row_perm(ns) = i;
        ps.col_perm(ns) = last(i);
        ++ns;
      } else {
        ps.row_general(ng++) = i;
      }
    }
    for (int b = 0; b < ng; ++b) ps.row_perm(ns + b) = ps.row_general(b);
    int pos = ns;
    for (int j = 0; j < nu; ++j) {
      if (ps.col_class(j) != 0) continue;
      for (int b = 0; b < ng; ++b) {
        if (D(ps.row_general(b), j) != 0.0) {
          ps.col_class(j) = 2;
          ps.col_perm(pos++) = j;
          break;
        }
      }
    }
    ps.ns = ns;
    ps.nG = pos - ns;
    for (int j = 0; j < nu; ++j) {
      if (ps.col_class(j) == 0) ps.col_perm(pos++) = j;
    }
    // Runs of consecutive inputs in col_perm.
    ps.num_runs = 0;
    for (int i = 0; i < nu; ++i) {
      if (i == 0 || ps.col_perm(i) != ps.col_perm(i - 1) + 1) {
        ps.run_dst(ps.num_runs) = i;
        ps.run_src(ps.num_runs) = ps.col_perm(i);
        ++ps.num_runs;
      }
    }
    ps.run_dst(ps.num_runs) = nu;
    return ng <= ps.nG;
  }

  // Householder QR of DG^T (nG x ng), the explicit QG, the triangular R of the whole
  // stage and the rank test: kRankDeficientConstraints, or kNumericalFailure if D holds a
  // non-finite entry (it reaches R's diagonal through the QR).
  QpStatus factorGeneralRows(const LqStage& stage, ProjectedStage& ps) const {
    const int nc = ps.nc, ns = ps.ns, nG = ps.nG, ng = nc - ns;
    const auto D = stage.D();
    auto R = ps.Rtri.topLeftCorner(nc, nc);
    R.setZero();
    for (int a = 0; a < ns; ++a) {
      R(a, a) = D(ps.row_perm(a), ps.col_perm(a));
      for (int b = 0; b < ng; ++b) R(a, ns + b) = D(ps.row_perm(ns + b), ps.col_perm(a));
    }
    // Unpivoted Householder QR of DG^T: rank(DG) < ng  <=>  some R_ii = 0 (R triangular).
    // Plain loops on the column-major buffer: for these sizes (12 x 8 in a trot stage) they are
    // several times faster than Eigen's blocked Householder kernels, whose per-call set-up
    // dominates. Conventions of Eigen's makeHouseholder: H_j = I - tau_j v_j v_j^T,
    // v_j = [1; essential], beta_j = -sign(alpha) ||x||, and tau_j = 0 if x's tail is zero.
    const Eigen::Index ld = ps.qr.rows();
    double* a = ps.qr.data();
    double* tau = ps.h_coeffs.data();
    for (int b = 0; b < ng; ++b) {
      for (int i = 0; i < nG; ++i) a[i + b * ld] = D(ps.row_perm(ns + b), ps.col_perm(ns + i));
    }
    for (int j = 0; j < ng; ++j) {
      double* x = a + j + j * ld;  // x = A(j:nG, j)
      const int len = nG - j;
      double tail = 0.0;
      for (int i = 1; i < len; ++i) tail += x[i] * x[i];
      const double alpha = x[0];
      if (tail <= std::numeric_limits<double>::min()) {
        tau[j] = 0.0;
        for (int i = 1; i < len; ++i) x[i] = 0.0;
        continue;  // H_j = I; R_jj = alpha
      }
      double beta = std::sqrt(alpha * alpha + tail);
      if (alpha >= 0.0) beta = -beta;
      tau[j] = (beta - alpha) / beta;
      const double scale = 1.0 / (alpha - beta);
      for (int i = 1; i < len; ++i) x[i] *= scale;
      x[0] = beta;
      for (int c = j + 1; c < ng; ++c) applyReflector(x, len, tau[j], a + j + c * ld);
    }
    for (int b = 0; b < ng; ++b) {
      for (int i = 0; i <= b; ++i) R(ns + i, ns + b) = a[i + b * ld];
    }
    const double r_max = R.diagonal().cwiseAbs().maxCoeff();
    const double r_min = R.diagonal().cwiseAbs().minCoeff();
    if (!std::isfinite(R.sum())) return QpStatus::kNumericalFailure;
    if (!(r_min > rank_tolerance_ * r_max)) return QpStatus::kRankDeficientConstraints;
    if (ng == 0) return QpStatus::kSuccess;

    // QG = H_0 ... H_{ng-1} by backward accumulation onto the identity (LAPACK's dorg2r): when
    // H_j is applied, columns < j of rows >= j are still zero, so only the trailing block moves.
    const Eigen::Index lq = ps.QG.rows();
    double* q = ps.QG.data();
    for (int c = 0; c < nG; ++c) {
      for (int i = 0; i < nG; ++i) q[i + c * lq] = (i == c) ? 1.0 : 0.0;
    }
    for (int j = ng - 1; j >= 0; --j) {
      if (tau[j] == 0.0) continue;
      const double* v = a + j + j * ld;  // v = [1; essential]
      for (int c = j; c < nG; ++c) applyReflector(v, nG - j, tau[j], q + j + c * lq);
    }
    return QpStatus::kSuccess;
  }

  // v.segment(ns, nG) <- QG^T v.segment(ns, nG) in place, reflector by reflector:
  // QG^T = H_{ng-1} ... H_0 (each H_j symmetric), so H_0 is applied first. No scratch needed.
  template <typename Vec>
  static void rotateTransposeInPlace(const ProjectedStage& ps, Vec& v) {
    const int ns = ps.ns, nG = ps.nG, ng = ps.nc - ps.ns;
    double* vg = v.data() + ns;  // contiguous: v is a VectorXd segment
    for (int j = 0; j < ng; ++j) {
      const double tau = ps.h_coeffs(j);
      if (tau == 0.0) continue;
      // H_j acts on rows j.. with v_j = [1; qr(j+1:, j)].
      applyReflector(&ps.qr.coeffRef(j, j), nG - j, tau, vg + j);
    }
  }

  // y <- (I - tau v v^T) y for a Householder vector v = [1; v[1..len)] (v[0] is not read: it
  // holds R_jj in the QR storage) and a contiguous y of length len.
  static void applyReflector(const double* v, int len, double tau, double* y) {
    double dot = y[0];
    for (int i = 1; i < len; ++i) dot += v[i] * y[i];
    dot *= tau;
    y[0] -= dot;
    for (int i = 1; i < len; ++i) y[i] -= dot * v[i];
  }

  // True if every entry of @p m is exactly 0 (a NaN is not: it fails the comparison).
  static bool isZero(const Eigen::MatrixXd& m) {
    const double* p = m.data();
    const Eigen::Index n = m.size();
    int nonzero = 0;
    for (Eigen::Index i = 0; i < n; ++i) nonzero |= p[i] != 0.0;  // no early exit: vectorizes
    return nonzero == 0;
  }

  static int maxOf(const std::vector<int>& v) {
    return std::max(1, *std::max_element(v.begin(), v.end()));
  }

  LqDimensions dims_;
  double rank_tolerance_;
  ProjectionScratch scratch_;
  std::vector<ProjectedStage> stages_;
  int failed_stage_ = -1;
};

}  // namespace legged_nmpc
