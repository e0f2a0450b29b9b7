#pragma once
/// @file rnea.h
/// Floating-base inverse dynamics by the recursive Newton-Euler algorithm (Featherstone, RBDA
/// Table 5.1), in body frames, with our coordinates at the boundary:
///   tau = M(q) a + b(q, v),  a = dv/dt,  gravity -9.81 z (world).
/// The first 6 entries of tau are dual to v's base part: [force (world); torque about the base
/// origin (world)]; the rest are joint torques (nj, leg order).

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross

#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"

namespace legged_nmpc {

/// Gravitational acceleration in world (m/s^2), README.md "Conventions".
inline constexpr double kGravity = 9.81;

namespace internal {

/// RNEA with optional velocity/acceleration terms; writes @p tau_out (nv).
template <typename Scalar, typename ConfigVector, typename TangentVector, typename AccelVector,
          typename OutVector>
void rneaImpl(const RobotModel& model, RobotDataTpl<Scalar>& data,
              const Eigen::MatrixBase<ConfigVector>& q, const Eigen::MatrixBase<TangentVector>& v,
              const Eigen::MatrixBase<AccelVector>& a, bool with_velocity, bool with_acceleration,
              Eigen::MatrixBase<OutVector>& tau_out) {
  using Vector3 = Vector3Tpl<Scalar>;
  using Vector6 = Vector6Tpl<Scalar>;
  forwardKinematicsPlacements(model, data, q);
  const Matrix3Tpl<Scalar>& R_WB = data.oMi[0].R;

  // Base: body twist nu = [R^T v_WB; R^T w]; d/dt nu = [R^T a_lin - w_B x v_B; R^T alpha]
  // (d/dt R^T = -[w_B]x R^T). Gravity enters as a fictitious upward acceleration of the base.
  Vector3 a_lin_W(Scalar(0), Scalar(0), Scalar(kGravity));
  Vector3 alpha_W = Vector3::Zero();
  if (with_acceleration) {
    a_lin_W += a.template head<3>();
    alpha_W = a.template segment<3>(3);
  }
  if (with_velocity) {
    data.v[0] = baseBodyTwist(R_WB, v);
  } else {
    data.v[0].setZero();
  }
  const Vector3 v_B = data.v[0].template head<3>(), w_B = data.v[0].template tail<3>();
  data.a[0].template head<3>() = R_WB.transpose() * a_lin_W - w_B.cross(v_B);
  data.a[0].template tail<3>() = R_WB.transpose() * alpha_W;
  const InertiaTpl<Scalar> Y0 = model.bodyInertia(0).template cast<Scalar>();
  data.f[0] = Y0 * data.a[0] + crossForce<Scalar>(data.v[0], Y0 * data.v[0]);

  for (int b = 1; b < model.numBodies(); ++b) {
    const int p = model.parent(b);
    const Vector3 axis = model.jointAxis(b).template cast<Scalar>();
    Vector6 S_qd = Vector6::Zero();
    if (with_velocity) S_qd.template tail<3>() = axis * v(jointIndexOfBody(b));
    data.v[b] = data.liMi[b].actInvMotion(data.v[p]) + S_qd;
    data.a[b] = data.liMi[b].actInvMotion(data.a[p]) + crossMotion<Scalar>(data.v[b], S_qd);
    if (with_acceleration) data.a[b].template tail<3>() += axis * a(jointIndexOfBody(b));
    const InertiaTpl<Scalar> Y = model.bodyInertia(b).template cast<Scalar>();
    data.f[b] = Y * data.a[b] + crossForce<Scalar>(data.v[b], Y * data.v[b]);
  }
  for (int b = model.numBodies() - 1; b > 0; --b) {
    tau_out(jointIndexOfBody(b)) = model.jointAxis(b).template cast<Scalar>().dot(data.f[b].template tail<3>());
    data.f[model.parent(b)] += data.liMi[b].actForce(data.f[b]);
  }
  // Base wrench from its own frame to world axes (still about the base origin).
  tau_out.template head<3>() = R_WB * data.f[0].template head<3>();
  tau_out.template segment<3>(3) = R_WB * data.f[0].template tail<3>();
}

}  // namespace internal

/// Inverse dynamics tau = M(q) a + b(q, v) for @p q (nq), @p v (nv), @p a (nv).
/// @return data.tau (nv).
template <typename Scalar, typename ConfigVector, typename TangentVector, typename AccelVector>
const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& rnea(const RobotModel& model,
                                                     RobotDataTpl<Scalar>& data,
                                                     const Eigen::MatrixBase<ConfigVector>& q,
                                                     const Eigen::MatrixBase<TangentVector>& v,
                                                     const Eigen::MatrixBase<AccelVector>& a) {
  internal::checkConfigurationSize<Scalar>(model, q);
  internal::checkVelocitySize<Scalar>(model, v);
  internal::checkVelocitySize<Scalar>(model, a, "a");
  internal::rneaImpl(model, data, q, v, a, true, true, data.tau);
  return data.tau;
}

/// Bias forces b(q, v) = C(q, v) v + g(q) (Coriolis, centrifugal, gravity), i.e. the
/// inverse dynamics at a = dv/dt = 0. @return data.nle (nv).
template <typename Scalar, typename ConfigVector, typename TangentVector>
const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& nonLinearEffects(
    const RobotModel& model, RobotDataTpl<Scalar>& data, const Eigen::MatrixBase<ConfigVector>& q,
    const Eigen::MatrixBase<TangentVector>& v) {
  internal::checkConfigurationSize<Scalar>(model, q);
  internal::checkVelocitySize<Scalar>(model, v);
  internal::rneaImpl(model, data, q, v, v, true, false, data.nle);
  return data.nle;
}

/// Generalized gravity g(q) (nv): the inverse dynamics at v = 0, a = 0. @return data.g.
template <typename Scalar, typename ConfigVector>
const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& computeGeneralizedGravity(
    const RobotModel& model, RobotDataTpl<Scalar>& data,
    const Eigen::MatrixBase<ConfigVector>& q) {
  internal::checkConfigurationSize<Scalar>(model, q);
  internal::rneaImpl(model, data, q, q, q, false, false, data.g);
  return data.g;
}

// Scalar = double with Eigen::VectorXd arguments is compiled once in the core
// (src/model/algorithms.cpp, which defines LEGGED_NMPC_MODEL_EXPLICIT_INSTANTIATION to hide
// these declarations): callers with exactly these types link to that copy instead of
// instantiating the bodies. Other argument types (AD scalars, fixed-size vectors, blocks)
// instantiate in the caller.
#ifndef LEGGED_NMPC_MODEL_EXPLICIT_INSTANTIATION
extern template const Eigen::VectorXd&
rnea<double, Eigen::VectorXd, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&, const Eigen::MatrixBase<Eigen::VectorXd>&);
extern template const Eigen::VectorXd& nonLinearEffects<double, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&);
extern template const Eigen::VectorXd& computeGeneralizedGravity<double, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&);
#endif

}  // namespace legged_nmpc
