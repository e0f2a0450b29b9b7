#pragma once
/// @file kinematics.h
/// Forward kinematics, foot positions and foot Jacobians of a RobotModel.
///
/// q = [p_WB (3), theta_WB ZYX (3), q_j (nj)], v = [v_WB (3, world), omega_WB (3, world),
/// v_j (nj)] (README.md "Conventions"). Internally each body's twist is kept in its own frame
/// (Featherstone); the base's body twist is [R_WB^T v_WB; R_WB^T omega_WB].

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "legged_nmpc/common/check.h"
#include "legged_nmpc/model/euler_zyx.h"
#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/model/spatial.h"

namespace legged_nmpc {

namespace internal {

/// checkSize() with the dimension's name after the expected size, as in
/// "q has size 17, expected 18 (nq); hint: ...".
inline void checkDimension(const char* what, long got, long expected, const char* dimension,
                           const char* hint) {
  if (got == expected) return;
  throw std::invalid_argument(std::string(what) + " has size " + std::to_string(got) +
                              ", expected " + std::to_string(expected) + " (" + dimension +
                              "); hint: " + hint);
}

template <typename Scalar, typename Derived>
void checkConfigurationSize(const RobotModel& model, const Eigen::MatrixBase<Derived>& q) {
  static_assert(std::is_same_v<typename Derived::Scalar, Scalar>,
                "q must have the scalar type of the RobotDataTpl");
  checkDimension("q", q.size(), model.nq(), "nq",
                 "q = [p_WB (3), theta_WB ZYX yaw-pitch-roll (3), q_j (nj, leg order)]");
}

template <typename Scalar, typename Derived>
void checkVelocitySize(const RobotModel& model, const Eigen::MatrixBase<Derived>& v,
                       const char* what = "v") {
  static_assert(std::is_same_v<typename Derived::Scalar, Scalar>,
                "v must have the scalar type of the RobotDataTpl");
  checkDimension(what, v.size(), model.nv(), "nv",
                 "v = [v_WB (3, world), omega_WB (3, world), v_j (nj, leg order)]");
}

/// The base body twist [R^T v_WB; R^T omega_WB] (own frame) from the first 6 entries of v.
template <typename Scalar, typename Derived>
Vector6Tpl<Scalar> baseBodyTwist(const Matrix3Tpl<Scalar>& R_WB,
                                 const Eigen::MatrixBase<Derived>& v) {
  Vector6Tpl<Scalar> nu;
  nu.template head<3>() = R_WB.transpose() * v.template head<3>();
  nu.template tail<3>() = R_WB.transpose() * v.template segment<3>(3);
  return nu;
}

/// Placements only (no size check).
template <typename Scalar, typename Derived>
void forwardKinematicsPlacements(const RobotModel& model, RobotDataTpl<Scalar>& data,
                                 const Eigen::MatrixBase<Derived>& q) {
  const Vector3Tpl<Scalar> theta = q.template segment<3>(3);
  data.liMi[0] = SE3Tpl<Scalar>(rotationMatrixZyx<Scalar>(theta), q.template head<3>());
  data.oMi[0] = data.liMi[0];
  using std::cos;
  using std::sin;
  for (int b = 1; b < model.numBodies(); ++b) {
    const SE3& X = model.jointPlacement(b);
    const Eigen::Matrix3d& RS = model.jointRotationSin(b);
    const Eigen::Matrix3d& RC = model.jointRotationCos(b);
    const Scalar s = sin(q(jointIndexOfBody(b))), one_minus_c = Scalar(1) - cos(q(jointIndexOfBody(b)));
    SE3Tpl<Scalar>& liMi = data.liMi[b];
    // Rodrigues with precomputed double factors: 18 scalar-times-double products.
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) liMi.R(r, c) = X.R(r, c) + s * RS(r, c) + one_minus_c * RC(r, c);
    }
    liMi.p = X.p.template cast<Scalar>();
    const SE3Tpl<Scalar>& oMp = data.oMi[model.parent(b)];
    data.oMi[b].R = oMp.R * liMi.R;
    data.oMi[b].p = oMp.R * X.p + oMp.p;  // double translation: mixed product
  }
}

}  // namespace internal

/// Body placements in world for configuration @p q (nq): fills data.liMi and data.oMi.
/// @return data.oMi (numBodies placements R_WB_i, p_WB_i).
template <typename Scalar, typename ConfigVector>
const std::vector<SE3Tpl<Scalar>>& forwardKinematics(const RobotModel& model,
                                                     RobotDataTpl<Scalar>& data,
                                                     const Eigen::MatrixBase<ConfigVector>& q) {
  internal::checkConfigurationSize<Scalar>(model, q);
  internal::forwardKinematicsPlacements(model, data, q);
  return data.oMi;
}

/// Placements and body twists (data.v, each in its own frame) for @p q (nq) and @p v (nv).
template <typename Scalar, typename ConfigVector, typename TangentVector>
const std::vector<SE3Tpl<Scalar>>& forwardKinematics(const RobotModel& model,
                                                     RobotDataTpl<Scalar>& data,
                                                     const Eigen::MatrixBase<ConfigVector>& q,
                                                     const Eigen::MatrixBase<TangentVector>& v) {
  internal::checkConfigurationSize<Scalar>(model, q);
  internal::checkVelocitySize<Scalar>(model, v);
  internal::forwardKinematicsPlacements(model, data, q);
  data.v[0] = internal::baseBodyTwist(data.oMi[0].R, v);
  for (int b = 1; b < model.numBodies(); ++b) {
    data.v[b] = data.liMi[b].actInvMotion(data.v[model.parent(b)]);
    data.v[b].template tail<3>() += model.jointAxis(b).template cast<Scalar>() * v(jointIndexOfBody(b));
  }
  return data.oMi;
}

/// Placement in world of frame @p frame_id (after forwardKinematics).
template <typename Scalar>
SE3Tpl<Scalar> framePlacement(const RobotModel& model, const RobotDataTpl<Scalar>& data,
                              int frame_id) {
  return data.oMi[model.frameBody(frame_id)] *
         model.framePlacement(frame_id).template cast<Scalar>();
}

/// Position in world of frame @p frame_id (3; after forwardKinematics).
template <typename Scalar>
Vector3Tpl<Scalar> framePosition(const RobotModel& model, const RobotDataTpl<Scalar>& data,
                                 int frame_id) {
  const SE3Tpl<Scalar>& oMb = data.oMi[model.frameBody(frame_id)];
  return oMb.actPoint(model.framePlacement(frame_id).p);
}

/// Position in world of the frame called @p frame_name (3; after forwardKinematics). Throws
/// std::invalid_argument naming the frame if the model has none of that name.
template <typename Scalar>
Vector3Tpl<Scalar> framePosition(const RobotModel& model, const RobotDataTpl<Scalar>& data,
                                 const std::string& frame_name) {
  return framePosition(model, data, model.frameId(frame_name));
}

/// Foot positions p_WF (numLegs x 3, leg order) from the placements of the last
/// forwardKinematics call. @return data.p_WF.
template <typename Scalar>
const std::vector<Vector3Tpl<Scalar>>& footPositions(const RobotModel& model,
                                                     RobotDataTpl<Scalar>& data) {
  for (int leg = 0; leg < model.numLegs(); ++leg) {
    data.p_WF[leg] = data.oMi[model.footBody(leg)].actPoint(model.footPlacement(leg).p);
  }
  return data.p_WF;
}

/// Foot Jacobians from the placements of the last forwardKinematics call: data.J_WF[leg]
/// (6 x nv, rows [v_F; w_F], world, in our v coordinates), data.J_leg[leg] (3x3) and
/// data.p_WF. Columns of joints outside the leg's chain stay zero.
template <typename Scalar>
const std::vector<Eigen::Matrix<Scalar, 6, Eigen::Dynamic>>& computeFootJacobians(
    const RobotModel& model, RobotDataTpl<Scalar>& data) {
  footPositions(model, data);
  const Vector3Tpl<Scalar>& p_WB = data.oMi[0].p;
  for (int leg = 0; leg < model.numLegs(); ++leg) {
    auto& J = data.J_WF[leg];
    const Vector3Tpl<Scalar>& p_WF = data.p_WF[leg];
    // Base columns: v_F = v_WB + omega x (p_WF - p_WB), w_F = omega.
    J.template block<3, 3>(0, 0).setIdentity();
    J.template block<3, 3>(0, 3) = -skew(p_WF - p_WB);
    J.template block<3, 3>(3, 0).setZero();
    J.template block<3, 3>(3, 3).setIdentity();
    for (int b = model.footBody(leg); b > 0; b = model.parent(b)) {
      const Vector3Tpl<Scalar> axis_W = data.oMi[b].R * model.jointAxis(b);
      J.template block<3, 1>(0, jointIndexOfBody(b)) = axis_W.cross(p_WF - data.oMi[b].p);
      J.template block<3, 1>(3, jointIndexOfBody(b)) = axis_W;
    }
    data.J_leg[leg] = J.template block<3, kJointsPerLeg>(0, 6 + RobotModel::legJoint(leg, 0));
  }
  return data.J_WF;
}

/// forwardKinematics(q) followed by computeFootJacobians. @return data.J_WF (numLegs x 6 x nv).
template <typename Scalar, typename ConfigVector>
const std::vector<Eigen::Matrix<Scalar, 6, Eigen::Dynamic>>& footJacobians(
    const RobotModel& model, RobotDataTpl<Scalar>& data,
    const Eigen::MatrixBase<ConfigVector>& q) {
  forwardKinematics(model, data, q);
  return computeFootJacobians(model, data);
}

/// The translational foot Jacobian of @p leg with respect to that leg's joint velocities
/// (3x3: d v_F / d (v_HAA, v_HFE, v_KFE), world), from the last computeFootJacobians /
/// footJacobians call. Used for tau_leg = -J_leg^T f.
template <typename Scalar>
const Matrix3Tpl<Scalar>& legJacobian(const RobotDataTpl<Scalar>& data, int leg) {
  return data.J_leg[leg];
}

/// The foot accelerations that do not come from a: [a_F; alpha_F] = J_WF a + dJ_WF/dt v, and
/// this returns dJ_WF/dt v per leg (6: classical linear acceleration of the foot point, angular
/// acceleration; world) at @p q (nq), @p v (nv). Needed to track foot accelerations (WBC).
/// Overwrites data.oMi, data.v and data.a. @return data.a_WF_bias.
template <typename Scalar, typename ConfigVector, typename TangentVector>
const std::vector<Vector6Tpl<Scalar>>& footBiasAccelerations(
    const RobotModel& model, RobotDataTpl<Scalar>& data, const Eigen::MatrixBase<ConfigVector>& q,
    const Eigen::MatrixBase<TangentVector>& v) {
  using Vector3 = Vector3Tpl<Scalar>;
  forwardKinematics(model, data, q, v);
  // Base at a = 0: d/dt [R^T v_WB; R^T w] = [-w_B x v_B; 0] (see rnea.h).
  const Vector3 v_B = data.v[0].template head<3>(), w_B = data.v[0].template tail<3>();
  data.a[0].template head<3>() = -w_B.cross(v_B);
  data.a[0].template tail<3>().setZero();
  for (int b = 1; b < model.numBodies(); ++b) {
    Vector6Tpl<Scalar> S_qd = Vector6Tpl<Scalar>::Zero();
    S_qd.template tail<3>() = model.jointAxis(b).template cast<Scalar>() * v(jointIndexOfBody(b));
    data.a[b] = data.liMi[b].actInvMotion(data.a[model.parent(b)]) +
                crossMotion<Scalar>(data.v[b], S_qd);
  }
  for (int leg = 0; leg < model.numLegs(); ++leg) {
    const int b = model.footBody(leg);
    const Vector3 r = model.footPlacement(leg).p.template cast<Scalar>();
    const Vector3 w = data.v[b].template tail<3>(), dw = data.a[b].template tail<3>();
    const Vector3 v_point = data.v[b].template head<3>() + w.cross(r);
    // p'' = R (dv/dt + dw/dt x r + w x v_point), body coordinates differentiated in the body.
    const Vector3 acc = data.a[b].template head<3>() + dw.cross(r) + w.cross(v_point);
    data.a_WF_bias[leg].template head<3>() = data.oMi[b].R * acc;
    data.a_WF_bias[leg].template tail<3>() = data.oMi[b].R * dw;
  }
  return data.a_WF_bias;
}

// Scalar = double with Eigen::VectorXd arguments is compiled once in the core
// (src/model/algorithms.cpp, which defines LEGGED_NMPC_MODEL_EXPLICIT_INSTANTIATION to hide
// these declarations): callers with exactly these types link to that copy instead of
// instantiating the bodies. Other argument types (AD scalars, fixed-size vectors, blocks)
// instantiate in the caller. The small accessors (framePlacement, framePosition, legJacobian)
// stay inline.
#ifndef LEGGED_NMPC_MODEL_EXPLICIT_INSTANTIATION
extern template const std::vector<SE3Tpl<double>>& forwardKinematics<double, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&);
extern template const std::vector<SE3Tpl<double>>&
forwardKinematics<double, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&);
extern template const std::vector<Vector3Tpl<double>>& footPositions<double>(
    const RobotModel&, RobotDataTpl<double>&);
extern template const std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>>&
computeFootJacobians<double>(const RobotModel&, RobotDataTpl<double>&);
extern template const std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>>&
footJacobians<double, Eigen::VectorXd>(const RobotModel&, RobotDataTpl<double>&,
                                       const Eigen::MatrixBase<Eigen::VectorXd>&);
extern template const std::vector<Vector6Tpl<double>>&
footBiasAccelerations<double, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&);
#endif

}  // namespace legged_nmpc
