#pragma once
/// @file centroidal_dynamics_reference.h
/// The centroidal dynamics written the straightforward way, on top of the rigid-body model's
/// generic algorithms (centroidal momentum matrix, A_b⁻¹ (h − A_j v_j), forward kinematics) and
/// templated on the scalar, plus its forward-mode AD linearization with Eigen's AutoDiffScalar
/// (fixed 48-wide derivatives: no heap allocation after construction).
///
/// It is the independent twin of CentroidalDynamics (centroidal_dynamics.h): the tests compare
/// both values and Jacobians against it, and the benchmark shows what the analytic, per-leg
/// structured version saves (AD through the 18-DoF tree costs tens of microseconds).
/// Not for the solver's hot loop.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <unsupported/Eigen/AutoDiff>  // needs Eigen/Core first

#include "legged_nmpc/common/check.h"
#include "legged_nmpc/model/centroidal.h"
#include "legged_nmpc/model/euler_zyx.h"
#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/ocp/dynamics/centroidal_dynamics.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {

/// f(s, u) (24) through the rigid-body model (paper eqs. 3–5, README.md "Conventions"), in world
/// coordinates throughout. kFullCentroidal uses the model's A(q) and its A_b⁻¹;
/// kSingleRigidBody uses A_b(θ) built from the frozen base-frame CoM offset @p com_nominal_B
/// and inertia @p inertia_nominal_B with A_j = 0, and the model's forward kinematics for the
/// feet.
template <typename Scalar>
Eigen::Matrix<Scalar, kStateDim, 1> centroidalFlowMapReference(
    const RobotModel& model, RobotDataTpl<Scalar>& data, CentroidalModelKind kind,
    const Eigen::Vector3d& com_nominal_B, const Eigen::Matrix3d& inertia_nominal_B,
    const Eigen::Matrix<Scalar, kStateDim, 1>& s, const Eigen::Matrix<Scalar, kInputDim, 1>& u) {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  const Scalar m(model.totalMass());
  Eigen::Matrix<Scalar, 18, 1> q;
  q << s.template segment<3>(state_index::kBasePosition),
      s.template segment<3>(state_index::kBaseOrientation),
      s.template segment<kNumJoints>(state_index::kJointPositions);
  const Vector3 theta = s.template segment<3>(state_index::kBaseOrientation);
  Eigen::Matrix<Scalar, 6, 1> h;
  h << m * s.template segment<3>(state_index::kComVelocity),
      m * s.template segment<3>(state_index::kAngularMomentum);
  const Eigen::Matrix<Scalar, kNumJoints, 1> v_j =
      u.template segment<kNumJoints>(input_index::kJointVelocities);

  Vector3 v_WB, omega_W, p_WC;
  if (kind == CentroidalModelKind::kFullCentroidal) {
    centroidalMomentumMatrix(model, data, q);  // also the placements for footPositions
    const Eigen::Matrix<Scalar, 6, 1> twist = computeBaseTwistFromMomentum(model, data, h, v_j);
    v_WB = twist.template head<3>();
    omega_W = twist.template tail<3>();
    p_WC = data.com;
  } else {
    forwardKinematics(model, data, q);
    const Matrix3 R = rotationMatrixZyx<Scalar>(theta);
    const Vector3 r_BC = R * com_nominal_B.template cast<Scalar>();  // base origin → CoM, world
    const Matrix3 I_W = R * inertia_nominal_B.template cast<Scalar>() * R.transpose();
    omega_W = I_W.inverse() * h.template tail<3>();
    v_WB = h.template head<3>() / m + r_BC.cross(omega_W);  // v_com = v_WB + ω × r_BC
    p_WC = s.template segment<3>(state_index::kBasePosition) + r_BC;
  }
  const auto& p_WF = footPositions(model, data);

  Eigen::Matrix<Scalar, kStateDim, 1> f;
  Vector3 force_sum = Vector3::Zero(), torque_sum = Vector3::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vector3 f_i = u.template segment<3>(input_index::contactForce(leg));
    force_sum += f_i;
    torque_sum += (p_WF[leg] - p_WC).cross(f_i);
  }
  f.template segment<3>(state_index::kComVelocity) =
      force_sum / m + CentroidalDynamics::gravity().template cast<Scalar>();
  f.template segment<3>(state_index::kAngularMomentum) = torque_sum / m;
  f.template segment<3>(state_index::kBasePosition) = v_WB;
  f.template segment<3>(state_index::kBaseOrientation) =
      eulerZyxRatesFromWorldAngularVelocity<Scalar>(theta, omega_W);
  f.template segment<kNumJoints>(state_index::kJointPositions) = v_j;
  return f;
}

/// f, ∂f/∂s and ∂f/∂u of centroidalFlowMapReference by forward-mode AD (48 directions).
class CentroidalDynamicsAutoDiff {
 public:
  using Derivatives = Eigen::Matrix<double, kStateDim + kInputDim, 1>;
  using AD = Eigen::AutoDiffScalar<Derivatives>;

  /// @p com_nominal_B, @p inertia_nominal_B: the SRBD's frozen quantities (unused by the full
  /// model), e.g. CentroidalDynamics::comNominalInBase() / inertiaNominalInBase().
  CentroidalDynamicsAutoDiff(const RobotModel& model, CentroidalModelKind kind,
                             const Eigen::Vector3d& com_nominal_B,
                             const Eigen::Matrix3d& inertia_nominal_B)
      : model_(model),
        kind_(kind),
        com_nominal_B_(com_nominal_B),
        inertia_nominal_B_(inertia_nominal_B),
        data_(model) {}

  /// Writes f (24), ∂f/∂s (24×24) and ∂f/∂u (24×24).
  void linearize(const StateVector& s, const InputVector& u, StateVector* f, StateMatrix* dfds,
                 StateInputMatrix* dfdu) {
    for (int i = 0; i < kStateDim; ++i) s_ad_(i) = AD(s(i), Derivatives::Unit(i));
    for (int i = 0; i < kInputDim; ++i) u_ad_(i) = AD(u(i), Derivatives::Unit(kStateDim + i));
    f_ad_ = centroidalFlowMapReference(model_, data_, kind_, com_nominal_B_, inertia_nominal_B_,
                                       s_ad_, u_ad_);
    for (int r = 0; r < kStateDim; ++r) {
      (*f)(r) = f_ad_(r).value();  // constants (gravity) carry zero derivatives
      dfds->row(r) = f_ad_(r).derivatives().head<kStateDim>().transpose();
      dfdu->row(r) = f_ad_(r).derivatives().tail<kInputDim>().transpose();
    }
  }

 private:
  const RobotModel& model_;
  CentroidalModelKind kind_;
  Eigen::Vector3d com_nominal_B_;
  Eigen::Matrix3d inertia_nominal_B_;
  RobotDataTpl<AD> data_;
  Eigen::Matrix<AD, kStateDim, 1> s_ad_, f_ad_;
  Eigen::Matrix<AD, kInputDim, 1> u_ad_;
};

}  // namespace legged_nmpc
