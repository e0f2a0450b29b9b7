#pragma once
/// @file configuration.h
/// Operations on the configuration q = [p_WB (3), theta_WB ZYX (3), q_j (nj)]: the standing
/// configuration, and integration along a velocity v = [v_WB, omega_WB (world), v_j] on the
/// configuration manifold (used by finite-difference checks and simple simulators).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "legged_nmpc/common/check.h"
#include "legged_nmpc/model/euler_zyx.h"
#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/robot_model.h"

namespace legged_nmpc {

/// ZYX Euler angles (yaw, pitch, roll) of @p R_WB, with yaw and roll unwrapped to the branch
/// nearest @p theta_near (so that small rotations give small angle changes). Pitch is in
/// [-pi/2, pi/2].
template <typename Scalar>
Vector3Tpl<Scalar> eulerZyxFromRotationMatrix(const Matrix3Tpl<Scalar>& R_WB,
                                              const Vector3Tpl<Scalar>& theta_near =
                                                  Vector3Tpl<Scalar>::Zero()) {
  using std::atan2;
  using std::sqrt;
  Vector3Tpl<Scalar> theta;
  theta(0) = atan2(R_WB(1, 0), R_WB(0, 0));
  theta(1) = atan2(-R_WB(2, 0), sqrt(R_WB(0, 0) * R_WB(0, 0) + R_WB(1, 0) * R_WB(1, 0)));
  theta(2) = atan2(R_WB(2, 1), R_WB(2, 2));
  for (int i : {0, 2}) {
    const double k = std::round((static_cast<double>(theta_near(i) - theta(i))) / (2.0 * M_PI));
    theta(i) += Scalar(2.0 * M_PI * k);
  }
  return theta;
}

/// The standing configuration (nq): base at (0, 0, legs.nominal_base_height), level
/// (theta = 0), joints at legs.default_joint_positions.
inline Eigen::VectorXd neutralConfiguration(const RobotModel& model, const LegFrames& legs) {
  checkSize("legs.default_joint_positions", legs.default_joint_positions.size(), model.nj(),
            "one entry per joint of the model (nj)");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q(2) = legs.nominal_base_height;
  q.tail(model.nj()) = legs.default_joint_positions;
  return q;
}

/// q (+) v dt (nq): p_WB += v_WB dt, R_WB <- Exp([omega_WB dt]x) R_WB (exact for constant
/// world angular velocity), q_j += v_j dt. Theta is re-extracted near its old value.
inline Eigen::VectorXd integrateConfiguration(const RobotModel& model, const Eigen::VectorXd& q,
                                              const Eigen::VectorXd& v, double dt) {
  internal::checkDimension("q", q.size(), model.nq(), "nq", "q = [p_WB, theta_WB ZYX, q_j]");
  internal::checkDimension("v", v.size(), model.nv(), "nv", "v = [v_WB, omega_WB (world), v_j]");
  Eigen::VectorXd out = q;
  out.head<3>() += dt * v.head<3>();
  const Eigen::Vector3d theta = q.segment<3>(3);
  const Eigen::Vector3d rotvec = dt * v.segment<3>(3);
  const double angle = rotvec.norm();
  Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();
  if (angle > 0.0) dR = Eigen::AngleAxisd(angle, rotvec / angle).toRotationMatrix();
  const Eigen::Matrix3d R = dR * rotationMatrixZyx<double>(theta);
  out.segment<3>(3) = eulerZyxFromRotationMatrix<double>(R, theta);
  out.tail(model.nj()) += dt * v.tail(model.nj());
  return out;
}

}  // namespace legged_nmpc
