#pragma once
/// @file foot_constraints.h
/// The foot equality constraints h(s, u) = 0 of one stage, paper eq. (8), from the contact flags
/// of that interval (flat ground, n̂ = e_z):
///   stance foot i:  v_WF_i(s, u) = 0                         (8a, 3 rows)
///   swing foot i:   f_i = 0                                  (8c, 3 rows)
///                   e_zᵀ v_WF_i(s, u) − v^REF_i(t) = 0        (8b, 1 row)
/// Rows are stacked leg by leg (LF, RF, LH, RH), each leg's rows in the order above: a trot
/// stage has 2·3 + 2·4 = 14 rows, a full stance 12, FLY 16 (kMaxFootConstraints).
///
/// Linearization: C = ∂h/∂s, D = ∂h/∂u exactly, from CentroidalDynamics::footVelocityLinearization
/// (analytic) for the velocity rows and the identity on the force for (8c). D has full row rank
/// in u whenever the leg Jacobians are non-singular: the velocity rows of foot i contain
/// R_WB J_BF,i on v_i (plus, for the full model, base-twist terms on all v_j), the force rows
/// the identity on f_i.
///
/// Nothing here allocates; the CentroidalDynamics instance is the caller's (one per thread).

#include <Eigen/Core>

#include "legged_nmpc/ocp/centroidal_dynamics.h"
#include "legged_nmpc/ocp/contact_flags.h"
#include "legged_nmpc/ocp/state_input_layout.h"

namespace legged_nmpc {

/// Upper bound of the rows of FootConstraints (all four feet in swing).
inline constexpr int kMaxFootConstraints = 4 * kNumLegs;

/// Number of rows of h for @p contacts: 3 per stance foot, 4 per swing foot.
constexpr int numFootConstraints(ContactFlags contacts) {
  return 3 * contacts.numStance() + 4 * contacts.numSwing();
}

/// Evaluates and linearizes the foot constraints (file comment).
class FootConstraints {
 public:
  using Residual = Eigen::Matrix<double, kMaxFootConstraints, 1>;

  /// h(s, u) into @p h (first numFootConstraints(contacts) entries); @p z_velocity_ref holds
  /// v^REF of each leg (used for swing legs only). Returns the number of rows.
  static int evaluate(CentroidalDynamics& dynamics, const StateVector& s, const InputVector& u,
                      ContactFlags contacts, const Eigen::Vector4d& z_velocity_ref,
                      Residual* h) {
    int row = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Eigen::Vector3d v = dynamics.footVelocity(s, u, leg);
      if (contacts.inContact(leg)) {
        h->segment<3>(row) = v;
        row += 3;
      } else {
        h->segment<3>(row) = u.segment<3>(input_index::contactForce(leg));
        (*h)(row + 3) = v.z() - z_velocity_ref(leg);
        row += 4;
      }
    }
    return row;
  }

  /// h and its Jacobians: writes rows 0..n−1 of @p e (h), @p C (n×24, ∂h/∂s), @p D (n×24, ∂h/∂u)
  /// and returns n. The matrices must have at least n rows and 24 columns (not checked).
  template <typename MatC, typename MatD, typename VecE>
  static int linearize(CentroidalDynamics& dynamics, const StateVector& s, const InputVector& u,
                       ContactFlags contacts, const Eigen::Vector4d& z_velocity_ref, MatC&& C,
                       MatD&& D, VecE&& e, Eigen::Vector3d* v_scratch, Matrix3xState* dv_ds,
                       Matrix3xInput* dv_du) {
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
        e(row + 3) = v_scratch->z() - z_velocity_ref(leg);
        C.row(row + 3) = dv_ds->row(2);
        D.row(row + 3) = dv_du->row(2);
        row += 4;
      }
    }
    return row;
  }
};

}  // namespace legged_nmpc
