// Compiled once in the core: the projection is not a template and runs once per stage; only
// the small per-vector rotations stay inline in the header.
#include "legged_nmpc/solver/constraint_projection.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace legged_nmpc {

ProjectedStage::ProjectedStage(int nx, int nx_next, int nu, int nc_max)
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

ProjectionScratch::ProjectionScratch(int nx, int nx_next, int nu, int nc_cap) {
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

ConstraintProjection::ConstraintProjection(const LqDimensions& dims, double rank_tolerance)
    : dims_((dims.validate(), dims)),
      rank_tolerance_(rank_tolerance),
      scratch_(makeScratch()) {
  for (int k = 0; k < dims.horizon(); ++k) {
    stages_.emplace_back(dims.nx[k], dims.nx[k + 1], dims.nu[k], dims.nc_max[k]);
  }
}

QpStatus ConstraintProjection::projectStage(const LqStage& stage, int k, ProjectionScratch& sc) {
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

ProjectionScratch ConstraintProjection::makeScratch() const {
  return ProjectionScratch(maxOf(dims_.nx), maxOf(dims_.nx), maxOf(dims_.nu),
                           std::min(maxOf(dims_.nc_max), maxOf(dims_.nu)));
}

QpStatus ConstraintProjection::project(const LqProblem& problem) {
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

Eigen::MatrixXd ConstraintProjection::rotationMatrix(int k) const {
  const ProjectedStage& ps = projected(k);
  Eigen::MatrixXd w = Eigen::MatrixXd::Identity(ps.nu, ps.nu);
  Eigen::MatrixXd q(ps.nu, ps.nu);
  rotateToOriginal(k, w, q);
  return q;
}

// Splits the rows of D into selection and general rows and the inputs into [S | G | O]
// (file comment). Returns false if the general rows outnumber their support (rank deficient).
bool ConstraintProjection::classify(const LqStage& stage, ProjectedStage& ps) {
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
QpStatus ConstraintProjection::factorGeneralRows(const LqStage& stage, ProjectedStage& ps) const {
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
void ConstraintProjection::rotateTransposeInPlace(const ProjectedStage& ps, Vec& v) {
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
void ConstraintProjection::applyReflector(const double* v, int len, double tau, double* y) {
  double dot = y[0];
  for (int i = 1; i < len; ++i) dot += v[i] * y[i];
  dot *= tau;
  y[0] -= dot;
  for (int i = 1; i < len; ++i) y[i] -= dot * v[i];
}

// True if every entry of @p m is exactly 0 (a NaN is not: it fails the comparison).
bool ConstraintProjection::isZero(const Eigen::MatrixXd& m) {
  const double* p = m.data();
  const Eigen::Index n = m.size();
  int nonzero = 0;
  for (Eigen::Index i = 0; i < n; ++i) nonzero |= p[i] != 0.0;  // no early exit: vectorizes
  return nonzero == 0;
}

int ConstraintProjection::maxOf(const std::vector<int>& v) {
  return std::max(1, *std::max_element(v.begin(), v.end()));
}

}  // namespace legged_nmpc
