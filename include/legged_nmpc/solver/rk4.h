#pragma once
/// @file rk4.h
/// Explicit Runge-Kutta 4 over one shooting interval with exact first-order sensitivities
/// (paper eq. 14):
///
///   k1 = f(s, u),  k2 = f(s + dt/2 k1, u),  k3 = f(s + dt/2 k2, u),  k4 = f(s + dt k3, u),
///   s+ = s + dt/6 (k1 + 2 k2 + 2 k3 + k4),
///
/// and, differentiating every stage (chain rule, u held constant over the interval),
///
///   dk1/ds = F1,                    dk1/du = G1,
///   dk2/ds = F2 (I + dt/2 dk1/ds),  dk2/du = F2 dt/2 dk1/du + G2,      (Fi = df/ds, Gi = df/du
///   dk3/ds = F3 (I + dt/2 dk2/ds),  dk3/du = F3 dt/2 dk2/du + G3,       at stage i)
///   dk4/ds = F4 (I + dt   dk3/ds),  dk4/du = F4 dt   dk3/du + G4,
///   A = ds+/ds = I + dt/6 (dk1/ds + 2 dk2/ds + 2 dk3/ds + dk4/ds),  B = ds+/du likewise.
///
/// The products Fi * [dk/ds dk/du] dominate the cost (n x n x (n + m) each). For centroidal
/// dynamics most rows of df/ds are structurally zero (d/dt v_com depends on the forces only,
/// d/dt q_j = v_j): with R the range of rows of df/ds that may be non-zero (3..11 of the
/// 24-state centroidal model), every dk/ds is zero outside the rows R as well, so
///   dk/ds (rows R) = F_R + c F_RR dk_prev/ds (rows R),   dk/du (rows R) += c F_R dk_prev/du,
/// with F_R the rows R of F and F_RR its columns R too: 9 x 9 x 24 and 9 x 24 x 24 products
/// instead of two 24 x 24 x 24 ones (~3.7x fewer flops), all of fixed size. Rows outside R
/// MUST be zero in every df/ds the dynamics returns (a test of the dynamics checks it).
///
/// The Dynamics type provides
///   void linearize(const StateVector& s, const InputVector& u, StateVector* f,
///                  StateMatrix* dfds, StateInputMatrix* dfdu);
///   void flowMap(const StateVector& s, const InputVector& u, StateVector* f);
/// with fixed-size Eigen types of dimensions NX, NU.

#include <Eigen/Core>

#include "legged_nmpc/solver/small_kernels.h"

namespace legged_nmpc {

/// Workspace and result of one RK4 step of an NX-state, NU-input system whose df/ds may be
/// non-zero only in rows [RowBegin, RowBegin + RowCount) (all rows by default). Construct once
/// per thread; step() and stepWithSensitivities() allocate nothing.
template <int NX, int NU, int RowBegin = 0, int RowCount = NX>
class Rk4Integrator {
  static_assert(RowBegin >= 0 && RowCount > 0 && RowBegin + RowCount <= NX,
                "the rows of df/ds must lie within the state");

 public:
  using StateVector = Eigen::Matrix<double, NX, 1>;
  using InputVector = Eigen::Matrix<double, NU, 1>;
  using StateMatrix = Eigen::Matrix<double, NX, NX>;
  using StateInputMatrix = Eigen::Matrix<double, NX, NU>;

  static constexpr int dfdsRowBegin() { return RowBegin; }
  static constexpr int dfdsRowCount() { return RowCount; }

  /// s+ (NX) after one step of length @p dt from @p s under constant input @p u.
  template <typename Dynamics>
  void step(Dynamics& dynamics, const StateVector& s, const InputVector& u, double dt,
            StateVector* s_next) {
    dynamics.flowMap(s, u, &k1_);
    stage_ = s + (0.5 * dt) * k1_;
    dynamics.flowMap(stage_, u, &k2_);
    stage_ = s + (0.5 * dt) * k2_;
    dynamics.flowMap(stage_, u, &k3_);
    stage_ = s + dt * k3_;
    dynamics.flowMap(stage_, u, &k4_);
    *s_next = s + (dt / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  }

  /// s+ and its exact sensitivities A = ds+/ds (NX x NX), B = ds+/du (NX x NU): StateMatrix and
  /// StateInputMatrix, or Eigen::Map of such storage (e.g. of a caller's MatrixXd).
  template <typename Dynamics, typename AMatrix, typename BMatrix>
  void stepWithSensitivities(Dynamics& dynamics, const StateVector& s, const InputVector& u,
                             double dt, StateVector* s_next, AMatrix* A, BMatrix* B) {
    static_assert(AMatrix::RowsAtCompileTime == NX && AMatrix::ColsAtCompileTime == NX &&
                      BMatrix::RowsAtCompileTime == NX && BMatrix::ColsAtCompileTime == NU,
                  "A must be NX x NX and B NX x NU, of fixed size");
    const double h2 = 0.5 * dt;
    // Stage 1.
    dynamics.linearize(s, u, &k1_, &F_, &G_);
    cur_ = 0;
    sum_s_ = F_.template middleRows<RowCount>(RowBegin);
    sum_u_ = G_;
    Ks_[0] = sum_s_;
    Ku_[0] = G_;
    // Stages 2 and 3: dk/ds = F (I + c dk_prev/ds), dk/du = F c dk_prev/du + G.
    stage_ = s + h2 * k1_;
    dynamics.linearize(stage_, u, &k2_, &F_, &G_);
    propagate(h2);
    sum_s_ += 2.0 * Ks_[cur_];
    sum_u_ += 2.0 * Ku_[cur_];
    stage_ = s + h2 * k2_;
    dynamics.linearize(stage_, u, &k3_, &F_, &G_);
    propagate(h2);
    sum_s_ += 2.0 * Ks_[cur_];
    sum_u_ += 2.0 * Ku_[cur_];
    // Stage 4.
    stage_ = s + dt * k3_;
    dynamics.linearize(stage_, u, &k4_, &F_, &G_);
    propagate(dt);
    sum_s_ += Ks_[cur_];
    sum_u_ += Ku_[cur_];

    *s_next = s + (dt / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    A->setIdentity();
    A->template middleRows<RowCount>(RowBegin) += (dt / 6.0) * sum_s_;
    B->noalias() = (dt / 6.0) * sum_u_;
  }

 private:
  // Ks <- F_R + c F_RR Ks (Ks holds the rows R of dk/ds, the others are zero) and
  // Ku <- G + c F Ku, of which only the rows R differ from G; from buffer cur_ into the other.
  // The products run in the register-blocked kernels (Eigen's products of these odd fixed sizes
  // cost ~2x more): Fc = c F_R first, so that both are plain C = C_in + X B.
  void propagate(double c) {
    using kernels::ld;
    Fc_ = c * F_.template middleRows<RowCount>(RowBegin);
    const int next = 1 - cur_;
    kernels::gemmNN<kernels::Part::kFull, kernels::Op::kAdd>(
        RowCount, NX, RowCount, Fc_.data() + RowBegin * RowCount, ld(Fc_), Ks_[cur_].data(),
        ld(Ks_[cur_]), F_.data() + RowBegin, ld(F_), Ks_[next].data(), ld(Ks_[next]));
    Ku_[next] = G_;
    kernels::gemmNN<kernels::Part::kFull, kernels::Op::kAdd>(
        RowCount, NU, NX, Fc_.data(), ld(Fc_), Ku_[cur_].data(), ld(Ku_[cur_]),
        G_.data() + RowBegin, ld(G_), Ku_[next].data() + RowBegin, ld(Ku_[next]));
    cur_ = next;
  }

  StateVector k1_, k2_, k3_, k4_, stage_;
  StateMatrix F_;
  StateInputMatrix G_, sum_u_;
  StateInputMatrix Ku_[2];
  Eigen::Matrix<double, RowCount, NX> Ks_[2], sum_s_, Fc_;
  int cur_ = 0;
};

}  // namespace legged_nmpc
