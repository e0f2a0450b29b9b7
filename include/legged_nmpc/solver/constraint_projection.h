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

#include <Eigen/Core>
#include <vector>

#include "legged_nmpc/solver/lq_problem.h"
#include "legged_nmpc/solver/qp_status.h"
#include "legged_nmpc/solver/small_kernels.h"

namespace legged_nmpc {

/// Projected (unconstrained) data of one stage plus everything needed to map back.
struct ProjectedStage {
  /// Allocates for a stage with sizes nx -> nx_next, nu inputs and up to nc_max equalities.
  ProjectedStage(int nx, int nx_next, int nu, int nc_max);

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
  ProjectionScratch(int nx, int nx_next, int nu, int nc_cap);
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
                                double rank_tolerance = kDefaultRankTolerance);

  /// Projects stage @p k of @p problem into projected(k) using the projection's own scratch
  /// (not thread-safe; see the overload with a caller's scratch). Returns kSuccess,
  /// kRankDeficientConstraints (nc_k > nu_k or D_k rank deficient) or kNumericalFailure
  /// (non-finite D; other non-finite data propagates to the outputs, see file comment).
  /// Allocation-free.
  QpStatus projectStage(const LqStage& stage, int k) { return projectStage(stage, k, scratch_); }

  /// The same with a caller-owned @p sc (from makeScratch()): calls for distinct stages k with
  /// distinct scratch objects may run concurrently (each writes only projected(k) and @p sc).
  QpStatus projectStage(const LqStage& stage, int k, ProjectionScratch& sc);

  /// A scratch sized for every stage of this projection (allocates; one per thread).
  ProjectionScratch makeScratch() const;

  /// Projects all stages; on failure returns the status and sets failedStage().
  QpStatus project(const LqProblem& problem);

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
  Eigen::MatrixXd rotationMatrix(int k) const;

 private:
  // The implementation of projectStage() (constraint_projection.cpp).
  static bool classify(const LqStage& stage, ProjectedStage& ps);
  QpStatus factorGeneralRows(const LqStage& stage, ProjectedStage& ps) const;
  template <typename Vec>
  static void rotateTransposeInPlace(const ProjectedStage& ps, Vec& v);
  static void applyReflector(const double* v, int len, double tau, double* y);
  static bool isZero(const Eigen::MatrixXd& m);
  static int maxOf(const std::vector<int>& v);

  LqDimensions dims_;
  double rank_tolerance_;
  ProjectionScratch scratch_;
  std::vector<ProjectedStage> stages_;
  int failed_stage_ = -1;
};

}  // namespace legged_nmpc
