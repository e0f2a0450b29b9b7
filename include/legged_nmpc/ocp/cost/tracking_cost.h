#pragma once
/// @file tracking_cost.h
/// Quadratic tracking cost, paper eqs. (6)–(7):
///   l(s, u) = ½ (s − s^REF)ᵀ Q (s − s^REF) + ½ (u − u^REF)ᵀ R (u − u^REF),
///   Φ(s)    = ½ (s − s^REF)ᵀ Q (s − s^REF)   (terminal, same Q).
///
/// Q is diagonal (Tables 4–6). R = blkdiag(scaling · diag(w_f) (12, forces),
/// scaling · J_lᵀ diag(w_v,l) J_l per leg l (3×3 blocks, joint velocities)), where J_l is the
/// 3×3 translational Jacobian of foot l w.r.t. the leg's joints at the standing posture with a
/// level base (docs/method_notes.md note 3–4: the weights of Table 8 are on foot velocities relative to the base;
/// the velocity of foot l relative to the base is J_l v_l, so ½ v_footᵀ W v_foot = ½ v_lᵀ Jᵀ W J v_l).
///
/// Integration over time (decided here, documented in LocomotionProblem): the running cost of
/// interval k is Δt_k · l(s_k, u_k) (rectangle rule of ∫ l dt, as the reference toolbox does),
/// the terminal cost Φ is not weighted. The Hessians are exact (the cost is quadratic), so the
/// Gauss-Newton approximation (eq. 22) is the exact Hessian here.

#include <Eigen/Core>
#include <array>

#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"
#include "legged_nmpc/ocp/task_settings.h"

namespace legged_nmpc {

class RobotModel;

/// Q (24, diagonal) of @p w in the layout of s.
StateVector stateWeightDiagonal(const TrackingWeights& w);

/// R (24×24) of @p w with the foot-velocity weights mapped through the leg Jacobians
/// @p leg_jacobians (4 × 3×3, foot velocity relative to the base per leg joint velocity).
Eigen::Matrix<double, kInputDim, kInputDim> inputWeightMatrix(
    const TrackingWeights& w, const std::array<Eigen::Matrix3d, kNumLegs>& leg_jacobians);

/// The leg Jacobians (4 × 3×3) of @p model at the standing configuration of @p legs (level base,
/// so world = base axes): the foot velocity relative to the base per leg joint velocity.
std::array<Eigen::Matrix3d, kNumLegs> nominalLegJacobians(const RobotModel& model,
                                                          const LegFrames& legs);

/// The tracking cost (file comment). Immutable after construction; evaluation allocates nothing.
class TrackingCost {
 public:
  using InputMatrix = Eigen::Matrix<double, kInputDim, kInputDim>;

  /// From the weights and the nominal leg Jacobians (nominalLegJacobians()).
  TrackingCost(const TrackingWeights& weights,
               const std::array<Eigen::Matrix3d, kNumLegs>& leg_jacobians);

  /// Q diagonal (24).
  const StateVector& stateWeights() const { return q_diag_; }
  /// R (24×24, symmetric PSD).
  const InputMatrix& inputWeights() const { return R_; }

  /// ½ΔsᵀQΔs + ½ΔuᵀRΔu (eq. 6).
  double value(const StateVector& s, const StateVector& s_ref, const InputVector& u,
               const InputVector& u_ref) const {
    return terminalValue(s, s_ref) + inputValue(u, u_ref);
  }
  /// ½ΔsᵀQΔs (eq. 7 at the terminal node; also the state part of eq. 6).
  double terminalValue(const StateVector& s, const StateVector& s_ref) const {
    const StateVector ds = s - s_ref;
    return 0.5 * ds.dot(q_diag_.cwiseProduct(ds));
  }
  /// ½ΔuᵀRΔu.
  double inputValue(const InputVector& u, const InputVector& u_ref) const {
    const InputVector du = u - u_ref;
    return 0.5 * du.dot(R_ * du);
  }

  /// Adds @p weight × (Hessian, gradient) of the state part to @p Q (24×24) and @p q (24).
  template <typename MatQ, typename VecQ>
  void addStateQuadratic(double weight, const StateVector& s, const StateVector& s_ref,
                         MatQ& Q, VecQ& q) const {
    Q.diagonal() += weight * q_diag_;
    q += weight * q_diag_.cwiseProduct(s - s_ref);
  }
  /// Adds @p weight × (Hessian, gradient) of the input part to @p R (24×24) and @p r (24).
  template <typename MatR, typename VecR>
  void addInputQuadratic(double weight, const InputVector& u, const InputVector& u_ref, MatR& R,
                         VecR& r) const {
    R += weight * R_;
    r.noalias() += weight * (R_ * (u - u_ref));
  }

 private:
  StateVector q_diag_;
  InputMatrix R_;
};

}  // namespace legged_nmpc
