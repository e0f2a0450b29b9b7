#pragma once
/// @file foot_constraints.h
/// The foot equality constraints h(s, u) = 0 of one stage, paper eq. (8), from the contact flags
/// of that interval (flat ground, n̂ = e_z):
///   stance foot i:  v_WF_i(s, u) = 0                         (8a, 3 rows)
///   swing foot i:   f_i = 0                                  (8c, 3 rows)
///                   e_zᵀ v_WF_i(s, u) − (v^REF_i(t) + k_p (z^REF_i(t) − e_zᵀ p_WF_i(s))) = 0
///                                                            (8b with feedback, 1 row)
/// Rows are stacked leg by leg (LF, RF, LH, RH), each leg's rows in the order above: a trot
/// stage has 2·3 + 2·4 = 14 rows, a full stance 12, FLY 16 (kMaxFootConstraints).
///
/// The position term of (8b). The paper's (8b) prescribes only the swing foot's normal
/// velocity, so a foot that is off its height profile (a late lift-off, a stumble, a swing that
/// the MPC replans from the measured state) stays off by the same amount until touchdown: the
/// plan lands it early or late. The reference toolbox's NormalVelocityConstraint adds a
/// proportional term, the velocity that brings the foot back to z^REF with time constant 1/k_p
/// (its "positionErrorGain"; 0 in its ANYmal example, i.e. off). Because z_WF depends on the
/// state, C gets the exact extra row k_p ∂z_WF/∂s; D is unchanged. k_p = 0 is the paper's (8b).
///
/// Linearization: C = ∂h/∂s, D = ∂h/∂u exactly, from CentroidalDynamics::footVelocityLinearization
/// (analytic) for the velocity rows, footPositionJacobian for the position term, and the
/// identity on the force for (8c). D has full row rank in u whenever the leg Jacobians are
/// non-singular: the velocity rows of foot i contain R_WB J_BF,i on v_i (plus, for the full
/// model, base-twist terms on all v_j), the force rows the identity on f_i.
///
/// Nothing here allocates; the CentroidalDynamics instance is the caller's (one per thread).

#include <Eigen/Core>

#include "legged_nmpc/ocp/dynamics/centroidal_dynamics.h"
#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {

/// Upper bound of the rows of FootConstraints (all four feet in swing).
inline constexpr int kMaxFootConstraints = 4 * kNumLegs;

/// Number of rows of h for @p contacts: 3 per stance foot, 4 per swing foot.
constexpr int numFootConstraints(ContactFlags contacts) {
  return 3 * contacts.numStance() + 4 * contacts.numSwing();
}

/// The swing references of (8b) at one node, per leg in leg order (used for swing legs only).
struct SwingConstraintReference {
  Eigen::Vector4d z_velocity = Eigen::Vector4d::Zero();  ///< v^REF_i(t) (m/s)
  Eigen::Vector4d z_position = Eigen::Vector4d::Zero();  ///< z^REF_i(t) (m, world z)
};

/// Evaluates and linearizes the foot constraints (file comment).
class FootConstraints {
 public:
  using Residual = Eigen::Matrix<double, kMaxFootConstraints, 1>;

  /// h(s, u) into @p h (first numFootConstraints(contacts) entries) with the swing references
  /// @p ref and the position error gain @p position_gain = k_p (1/s, ≥ 0; 0 = the paper's 8b).
  /// Returns the number of rows.
  static int evaluate(CentroidalDynamics& dynamics, const StateVector& s, const InputVector& u,
                      ContactFlags contacts, const SwingConstraintReference& ref,
                      double position_gain, Residual* h);

  /// h and its Jacobians: writes rows 0..n−1 of @p e (h), @p C (n×24, ∂h/∂s), @p D (n×24, ∂h/∂u)
  /// and returns n. The matrices must have at least n rows and 24 columns (not checked).
  /// @p v_scratch, @p dv_ds, @p dv_du, @p dp_ds are the caller's scratch (no allocation here).
  template <typename MatC, typename MatD, typename VecE>
  static int linearize(CentroidalDynamics& dynamics, const StateVector& s, const InputVector& u,
                       ContactFlags contacts, const SwingConstraintReference& ref,
                       double position_gain, MatC&& C, MatD&& D, VecE&& e,
                       Eigen::Vector3d* v_scratch, Matrix3xState* dv_ds, Matrix3xInput* dv_du,
                       Matrix3xState* dp_ds) {
    int row = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      dynamics.footVelocityLinearization(s, u, leg, *v_scratch, *dv_ds, *dv_du);
      if (contacts.inContact(leg)) {
        e.template segment<3>(row) = *v_scratch;
        C.template middleRows<3>(row) = *dv_ds;
        D.template middleRows<3>(row) = *dv_du;
        row += 3;
      } else {
        const int f = input_index::contactForce(leg);
        e.template segment<3>(row) = u.segment<3>(f);
        C.template middleRows<3>(row).setZero();
        D.template middleRows<3>(row).setZero();
        D.template block<3, 3>(row, f).setIdentity();
        e(row + 3) = v_scratch->z() - ref.z_velocity(leg);
        C.row(row + 3) = dv_ds->row(2);
        D.row(row + 3) = dv_du->row(2);
        if (position_gain != 0.0) {
          // −k_p (z^REF − z_WF(s)): + k_p z_WF in the residual, + k_p ∂z_WF/∂s in C, from the
          // kinematics cached at (s, u) by the foot velocity above.
          const double z = dynamics.footPosition(s, u, leg).z();
          e(row + 3) -= position_gain * (ref.z_position(leg) - z);
          dynamics.footPositionJacobian(s, u, leg, *dp_ds);
          C.row(row + 3) += position_gain * dp_ds->row(2);
        }
        row += 4;
      }
    }
    return row;
  }
};

}  // namespace legged_nmpc
