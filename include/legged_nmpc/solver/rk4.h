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
/// d/dt q_j = v_j), so the integrator takes the range of rows of df/ds that may be non-zero and
/// multiplies only those: for the 24-state centroidal model that is rows 3..11, ~2.7x fewer
/// flops. Rows outside the range MUST be zero in every df/ds the dynamics returns (a test of
/// the dynamics checks it).
///
/// The Dynamics type provides
///   void linearize(const StateVector& s, const InputVector& u, StateVector* f,
///                  StateMatrix* dfds, StateInputMatrix* dfdu);
///   void flowMap(const StateVector& s, const InputVector& u, StateVector* f);
/// with fixed-size Eigen types of dimensions NX, NU.

#include <Eigen/Core>

namespace legged_nmpc {

/// Workspace and result of one RK4 step of an NX-state, NU-input system. Construct once per
/// thread; step() and stepWithSensitivities() allocate nothing.
template <int NX, int NU>
class Rk4Integrator {
 public:
  using StateVector = Eigen::Matrix<double, NX, 1>;
  using InputVector = Eigen::Matrix<double, NU, 1>;
  using StateMatrix = Eigen::Matrix<double, NX, NX>;
  using StateInputMatrix = Eigen::Matrix<double, NX, NU>;

  /// @param dfds_row_begin, dfds_row_count  the rows of df/ds that may be non-zero (all rows by
  ///        default). Rows outside this range must be identically zero for every (s, u).
  explicit Rk4Integrator(int dfds_row_begin = 0, int dfds_row_count = NX)
      : row_begin_(dfds_row_begin), row_count_(dfds_row_count) {}

  int dfdsRowBegin() const { return row_begin_; }
  int dfdsRowCount() const { return row_count_; }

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

  /// s+ and its exact sensitivities A = ds+/ds (NX x NX), B = ds+/du (NX x NU).
  template <typename Dynamics>
  void stepWithSensitivities(Dynamics& dynamics, const StateVector& s, const InputVector& u,
                             double dt, StateVector* s_next, StateMatrix* A, StateInputMatrix* B) {
    const double h2 = 0.5 * dt;
    // Stage 1.
    dynamics.linearize(s, u, &k1_, &F_, &G_);
    Ks_ = F_;
    Ku_ = G_;
    sum_s_ = Ks_;
    sum_u_ = Ku_;
    // Stages 2 and 3: dk/ds = F (I + c dk_prev/ds), dk/du = F c dk_prev/du + G.
    stage_ = s + h2 * k1_;
    dynamics.linearize(stage_, u, &k2_, &F_, &G_);
    propagate(h2);
    sum_s_ += 2.0 * Ks_;
    sum_u_ += 2.0 * Ku_;
    stage_ = s + h2 * k2_;
    dynamics.linearize(stage_, u, &k3_, &F_, &G_);
    propagate(h2);
    sum_s_ += 2.0 * Ks_;
    sum_u_ += 2.0 * Ku_;
    // Stage 4.
    stage_ = s + dt * k3_;
    dynamics.linearize(stage_, u, &k4_, &F_, &G_);
    propagate(dt);
    sum_s_ += Ks_;
    sum_u_ += Ku_;

    *s_next = s + (dt / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    A->setIdentity();
    A->noalias() += (dt / 6.0) * sum_s_;
    B->noalias() = (dt / 6.0) * sum_u_;
  }

 private:
  // Ks <- F (I + c Ks), Ku <- F c Ku + G, using only the rows [row_begin_, row_begin_+count) of
  // F (the others are zero, so the same rows of the result are zero for Ks and equal G for Ku).
  void propagate(double c) {
    const int r0 = row_begin_;
    const int nr = row_count_;
    tmp_s_.topRows(nr).noalias() = F_.middleRows(r0, nr) * Ks_;
    tmp_u_.topRows(nr).noalias() = F_.middleRows(r0, nr) * Ku_;
    Ks_.setZero();
    Ks_.middleRows(r0, nr) = F_.middleRows(r0, nr) + c * tmp_s_.topRows(nr);
    Ku_ = G_;
    Ku_.middleRows(r0, nr) += c * tmp_u_.topRows(nr);
  }

  int row_begin_;
  int row_count_;
  StateVector k1_, k2_, k3_, k4_, stage_;
  StateMatrix F_, Ks_, sum_s_, tmp_s_;
  StateInputMatrix G_, Ku_, sum_u_, tmp_u_;
};

}  // namespace legged_nmpc
