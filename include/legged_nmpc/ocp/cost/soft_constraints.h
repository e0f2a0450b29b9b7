#pragma once
/// @file soft_constraints.h
/// The inequality constraints of one stage as relaxed-barrier penalties (paper eqs. 9, 10, 16,
/// 17), with exact gradients and the Gauss-Newton curvature of eq. (23):
///   friction cone of every stance foot   B(μ_c f_z − sqrt(f_x² + f_y² + ε))      (friction_cone.h)
///   joint position limits (state)        B(q_j − q_lower) + B(q_upper − q_j)
///   joint velocity limits (input)        B(v_j + v_limit) + B(v_limit − v_j)
/// Limits from the URDF (docs/method_notes.md note 1); infinite limits are skipped. The joint-limit constraints
/// are linear in s or u, so their Gauss-Newton Hessian B''(z) is exact; the friction cone uses
/// the curvature selected in the settings (Gauss-Newton by default).
///
/// Like the tracking cost, the penalties of interval k are weighted by its duration Δt_k (the
/// caller passes the weight). Allocation-free.
///
/// Gradient recentering (optional, on in config/anymal_c/task.yaml). A barrier has a non-zero
/// gradient everywhere inside its constraint, so it moves the optimum away from the reference
/// even when the reference is strictly feasible. For the friction cone of a stance foot at the
/// reference force m·g/n the slope is ≈ −μ/f_z per foot: against the force weight R = 1e-3 it
/// asks for ~0.8 N more per foot, which gravity forbids, so a standing plan drifts up and down
/// and its joints move (paper §4.1.2 reports the same non-zero knee velocities). The recentered
/// penalty subtracts the barrier's tangent at the reference z_ref (Wills & Heath 2004; Feller &
/// Ebenbauer 2017):
///   P_c(z) = P(z) − P(z_ref) − ∇P(z_ref)ᵀ (z − z_ref),
/// same curvature, zero value and zero gradient at the reference, and P_c ≥ 0 (P is convex), so
/// a feasible reference is a stationary point of cost + barriers again. The reference of the
/// state terms is s_ref (its joint positions), of the input terms u_ref (the forces of the
/// contact pattern and the joint velocities), i.e. the tracking cost's references.

#include <Eigen/Core>
#include <cmath>

#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/cost/friction_cone.h"
#include "legged_nmpc/ocp/cost/relaxed_barrier.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {

/// Joint limits of the robot in the layout of q_j / v_j (12 each).
struct JointLimits {
  Eigen::Matrix<double, kNumJoints, 1> position_lower;  ///< rad (−inf: none)
  Eigen::Matrix<double, kNumJoints, 1> position_upper;  ///< rad (+inf: none)
  Eigen::Matrix<double, kNumJoints, 1> velocity;        ///< |v_j| bound, rad/s (+inf: none)
};

/// Barrier penalties of one stage (file comment).
class SoftConstraints {
 public:
  /// @p use_position_limits / @p use_velocity_limits switch the joint-limit terms on;
  /// @p recenter selects gradient recentering about the references (file comment) in the
  /// overloads that take a reference.
  SoftConstraints(const JointLimits& limits, bool use_position_limits, bool use_velocity_limits,
                  const FrictionConeSettings& cone, const RelaxedBarrierSettings& barrier,
                  BarrierCurvature cone_curvature = BarrierCurvature::kGaussNewton,
                  bool recenter = false);

  /// Whether the reference overloads recenter.
  bool recentered() const { return recenter_; }

  /// Penalty of the state terms (joint position limits).
  double stateValue(const StateVector& s) const;

  /// Penalty of the input terms (friction cones of the stance feet, joint velocity limits).
  double inputValue(const InputVector& u, ContactFlags contacts) const;

  /// Adds @p weight × (value, gradient, Gauss-Newton Hessian) of the state terms; returns the
  /// unweighted value.
  template <typename MatQ, typename VecQ>
  double addStateQuadratic(double weight, const StateVector& s, MatQ& Q, VecQ& q) const {
    if (!use_position_) return 0.0;
    double value = 0.0;
    for (int j = 0; j < kNumJoints; ++j) {
      const int i = state_index::kJointPositions + j;
      const double x = s(i);
      if (std::isfinite(limits_.position_lower(j))) {
        const BarrierExpansion b = barrier_.expansion(x - limits_.position_lower(j));
        value += b.value;
        q(i) += weight * b.first;
        Q(i, i) += weight * b.second;
      }
      if (std::isfinite(limits_.position_upper(j))) {
        const BarrierExpansion b = barrier_.expansion(limits_.position_upper(j) - x);
        value += b.value;
        q(i) -= weight * b.first;
        Q(i, i) += weight * b.second;
      }
    }
    return value;
  }

  /// Adds @p weight × (value, gradient, Hessian) of the input terms; returns the unweighted value.
  template <typename MatR, typename VecR>
  double addInputQuadratic(double weight, const InputVector& u, ContactFlags contacts, MatR& R,
                           VecR& r) const {
    double value = 0.0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!contacts.inContact(leg)) continue;
      const int o = input_index::contactForce(leg);
      const ForceQuadraticModel m = cone_.barrierModel(u.segment<3>(o), cone_curvature_);
      value += m.value;
      r.template segment<3>(o) += weight * m.gradient;
      R.template block<3, 3>(o, o) += weight * m.hessian;
    }
    if (use_velocity_) {
      for (int j = 0; j < kNumJoints; ++j) {
        const int i = input_index::kJointVelocities + j;
        const double lim = limits_.velocity(j);
        if (!std::isfinite(lim)) continue;
        const BarrierExpansion lo = barrier_.expansion(u(i) + lim);
        const BarrierExpansion hi = barrier_.expansion(lim - u(i));
        value += lo.value + hi.value;
        r(i) += weight * (lo.first - hi.first);
        R(i, i) += weight * (lo.second + hi.second);
      }
    }
    return value;
  }

  /// Gradient of the state terms at @p s (24) into @p g.
  void stateGradient(const StateVector& s, StateVector* g) const;

  /// Gradient of the input terms at @p u (24) for @p contacts into @p g.
  void inputGradient(const InputVector& u, ContactFlags contacts, InputVector* g) const;

  // ---------------------------------------------------------------- with a reference
  // Recentered about the reference if recentered(), else the plain penalties above.

  /// Penalty of the state terms at @p s, recentered about @p s_ref.
  double stateValue(const StateVector& s, const StateVector& s_ref) const;

  /// Penalty of the input terms at @p u, recentered about @p u_ref.
  double inputValue(const InputVector& u, const InputVector& u_ref, ContactFlags contacts) const;

  /// addStateQuadratic recentered about @p s_ref (same Hessian); returns the unweighted value.
  template <typename MatQ, typename VecQ>
  double addStateQuadratic(double weight, const StateVector& s, const StateVector& s_ref,
                           MatQ& Q, VecQ& q) const {
    double value = addStateQuadratic(weight, s, Q, q);
    if (!recenter_) return value;
    StateVector g_ref;
    stateGradient(s_ref, &g_ref);
    q.noalias() -= weight * g_ref;
    return value - stateValue(s_ref) - g_ref.dot(s - s_ref);
  }

  /// addInputQuadratic recentered about @p u_ref (same Hessian); returns the unweighted value.
  template <typename MatR, typename VecR>
  double addInputQuadratic(double weight, const InputVector& u, const InputVector& u_ref,
                           ContactFlags contacts, MatR& R, VecR& r) const {
    double value = addInputQuadratic(weight, u, contacts, R, r);
    if (!recenter_) return value;
    InputVector g_ref;
    inputGradient(u_ref, contacts, &g_ref);
    r.noalias() -= weight * g_ref;
    return value - inputValue(u_ref, contacts) - g_ref.dot(u - u_ref);
  }

  /// Smallest friction-cone margin μ_c f_z − sqrt(f_x² + f_y² + ε) over the stance feet (N);
  /// +inf if no foot is in contact.
  double frictionMargin(const InputVector& u, ContactFlags contacts) const;

  /// The friction cone.
  const FrictionCone& frictionCone() const { return cone_; }
  /// The joint limits.
  const JointLimits& jointLimits() const { return limits_; }

 private:
  JointLimits limits_;
  bool use_position_;
  bool use_velocity_;
  FrictionCone cone_;
  RelaxedBarrier barrier_;
  BarrierCurvature cone_curvature_;
  bool recenter_;
};

}  // namespace legged_nmpc
