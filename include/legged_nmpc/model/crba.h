#pragma once
/// @file crba.h
/// Joint-space inertia matrix by the composite rigid-body algorithm (Featherstone, RBDA
/// Table 6.2), in our v coordinates: (1/2) v^T M(q) v is the kinetic energy.
/// Body-frame M_body relates to ours by v_body = T v with T = blkdiag(R_WB^T, R_WB^T, 1), so
/// M = T^T M_body T: the base rows/columns are rotated to world axes.

#include <Eigen/Core>

#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"

namespace legged_nmpc {

namespace internal {

/// Composite inertias data.Ycrb (each in its own body frame) from data.liMi.
template <typename Scalar>
void compositeInertias(const RobotModel& model, RobotDataTpl<Scalar>& data) {
  for (int b = 0; b < model.numBodies(); ++b) {
    data.Ycrb[b] = model.bodyInertia(b).template cast<Scalar>();
  }
  for (int b = model.numBodies() - 1; b > 0; --b) {
    data.Ycrb[model.parent(b)] =
        data.Ycrb[model.parent(b)] + data.Ycrb[b].se3Action(data.liMi[b]);
  }
}

}  // namespace internal

/// Joint-space inertia matrix M(q) (nv x nv, symmetric, both triangles filled) for @p q (nq).
/// @return data.M.
template <typename Scalar, typename ConfigVector>
const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& crba(
    const RobotModel& model, RobotDataTpl<Scalar>& data,
    const Eigen::MatrixBase<ConfigVector>& q) {
  using Vector6 = Vector6Tpl<Scalar>;
  internal::checkConfigurationSize<Scalar>(model, q);
  internal::forwardKinematicsPlacements(model, data, q);
  internal::compositeInertias(model, data);
  const Matrix3Tpl<Scalar>& R_WB = data.oMi[0].R;
  auto& M = data.M;
  for (int b = model.numBodies() - 1; b > 0; --b) {
    const int col = jointIndexOfBody(b);
    // F = Ycrb_b S_b, carried up the chain: M(row(k), col) = S_k^T F in body k's frame.
    Vector6 S = Vector6::Zero();
    S.template tail<3>() = model.jointAxis(b).template cast<Scalar>();
    Vector6 F = data.Ycrb[b] * S;
    M(col, col) = S.template tail<3>().dot(F.template tail<3>());
    int k = b;
    while (model.parent(k) > 0) {
      F = data.liMi[k].actForce(F);
      k = model.parent(k);
      M(jointIndexOfBody(k), col) =
          model.jointAxis(k).template cast<Scalar>().dot(F.template tail<3>());
      M(col, jointIndexOfBody(k)) = M(jointIndexOfBody(k), col);
    }
    F = data.liMi[k].actForce(F);  // into the base frame, then world axes
    M.template block<3, 1>(0, col) = R_WB * F.template head<3>();
    M.template block<3, 1>(3, col) = R_WB * F.template tail<3>();
    M.template block<1, 3>(col, 0) = M.template block<3, 1>(0, col).transpose();
    M.template block<1, 3>(col, 3) = M.template block<3, 1>(3, col).transpose();
  }
  // Base block: the total composite inertia with its axes rotated to world.
  const SE3Tpl<Scalar> rotate(R_WB, Vector3Tpl<Scalar>::Zero());
  M.template topLeftCorner<6, 6>() = data.Ycrb[0].se3Action(rotate).matrix();
  return M;
}

// Scalar = double with an Eigen::VectorXd q is compiled once in the core
// (src/model/algorithms.cpp, which defines LEGGED_NMPC_MODEL_EXPLICIT_INSTANTIATION to hide
// this declaration): callers with exactly this type link to that copy instead of instantiating
// the body. Other argument types (AD scalars, fixed-size vectors, blocks) instantiate in the
// caller.
#ifndef LEGGED_NMPC_MODEL_EXPLICIT_INSTANTIATION
extern template const Eigen::MatrixXd& crba<double, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&);
#endif

}  // namespace legged_nmpc
