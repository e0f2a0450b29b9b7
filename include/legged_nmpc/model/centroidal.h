#pragma once
/// @file centroidal.h
/// Centre of mass and centroidal momentum (Orin, Goswami & Lee 2013) in our coordinates:
///   h = [m v_com; L_com] (world axes, angular momentum about the CoM) = A(q) v,
///   A = [A_b A_j] (6 x 6, 6 x nj), A_b = [[m 1, -m [p_com - p_WB]x], [0, I_com]],
/// and the inverse used by the centroidal dynamics (README.md "Conventions", paper eq. for the base
/// twist): [v_WB; omega_WB] = A_b^-1 (h - A_j v_j).

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross
#include <type_traits>

#include "legged_nmpc/common/check.h"
#include "legged_nmpc/model/crba.h"
#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"

namespace legged_nmpc {

/// Centre of mass p_WCoM (3) at @p q (nq); also sets data.mass. @return data.com.
template <typename Scalar, typename ConfigVector>
const Vector3Tpl<Scalar>& centerOfMass(const RobotModel& model, RobotDataTpl<Scalar>& data,
                                       const Eigen::MatrixBase<ConfigVector>& q) {
  forwardKinematics(model, data, q);
  Vector3Tpl<Scalar> sum = Vector3Tpl<Scalar>::Zero();
  for (int b = 0; b < model.numBodies(); ++b) {
    const Inertia& Y = model.bodyInertia(b);
    sum += data.oMi[b].actPoint(Y.com) * Y.mass;
  }
  data.mass = Scalar(model.totalMass());
  data.com = sum / data.mass;
  return data.com;
}

/// Centre of mass (data.com) and its velocity data.vcom (3, world) at @p q (nq), @p v (nv).
/// @return data.com.
template <typename Scalar, typename ConfigVector, typename TangentVector>
const Vector3Tpl<Scalar>& centerOfMass(const RobotModel& model, RobotDataTpl<Scalar>& data,
                                       const Eigen::MatrixBase<ConfigVector>& q,
                                       const Eigen::MatrixBase<TangentVector>& v) {
  forwardKinematics(model, data, q, v);
  Vector3Tpl<Scalar> sum = Vector3Tpl<Scalar>::Zero(), vsum = Vector3Tpl<Scalar>::Zero();
  for (int b = 0; b < model.numBodies(); ++b) {
    const Inertia& Y = model.bodyInertia(b);
    const Vector3Tpl<Scalar> c = Y.com.template cast<Scalar>();
    sum += Scalar(Y.mass) * data.oMi[b].actPoint(c);
    const Vector3Tpl<Scalar> v_c =
        data.v[b].template head<3>() + data.v[b].template tail<3>().cross(c);
    vsum += Scalar(Y.mass) * (data.oMi[b].R * v_c);
  }
  data.mass = Scalar(model.totalMass());
  data.com = sum / data.mass;
  data.vcom = vsum / data.mass;
  return data.com;
}

/// Centroidal momentum matrix A(q) (6 x nv) at @p q (nq). Also sets data.mass, data.com
/// (p_WCoM) and data.I_com (locked inertia about the CoM, world axes). @return data.Ag.
///
/// Computed in world axes relative to the base origin (not with body-frame composite
/// inertias as crba does): subtrees then accumulate by plain additions, which keeps the
/// AutoDiffScalar path about three times cheaper. For the subtree below joint j (axis a_W
/// through p_j, r = p - p_WB), with first moment s = sum m_k r_k and inertia I_O about p_WB:
///   linear  = a_W x (s - m_sub r_j),
///   angular = I_O a_W - s x (a_W x r_j) - r_G x linear   (about the CoM, r_G = p_com - p_WB).
template <typename Scalar, typename ConfigVector>
const Eigen::Matrix<Scalar, 6, Eigen::Dynamic>& centroidalMomentumMatrix(
    const RobotModel& model, RobotDataTpl<Scalar>& data,
    const Eigen::MatrixBase<ConfigVector>& q) {
  using Vector3 = Vector3Tpl<Scalar>;
  using Matrix3 = Matrix3Tpl<Scalar>;
  internal::checkConfigurationSize<Scalar>(model, q);
  internal::forwardKinematicsPlacements(model, data, q);
  const Vector3 p_WB = data.oMi[0].p;
  for (int b = 0; b < model.numBodies(); ++b) {
    const Inertia& Y = model.bodyInertia(b);
    const Matrix3& R = data.oMi[b].R;
    const Vector3 r = R * Y.com + (data.oMi[b].p - p_WB);
    const Matrix3 RI = R * Y.I_c;
    Matrix3& I = data.I_sub[b];
    // R I_c R^T + m (|r|^2 1 - r r^T), symmetric: upper triangle, then mirror.
    const Scalar r2 = r.squaredNorm();
    for (int i = 0; i < 3; ++i) {
      for (int j = i; j < 3; ++j) {
        I(i, j) = RI.row(i).dot(R.row(j)) - Y.mass * (r(i) * r(j));
        if (i == j) I(i, j) += Y.mass * r2;
        I(j, i) = I(i, j);
      }
    }
    data.mc_sub[b] = r * Y.mass;
  }
  for (int b = model.numBodies() - 1; b > 0; --b) {
    data.mc_sub[model.parent(b)] += data.mc_sub[b];
    data.I_sub[model.parent(b)] += data.I_sub[b];
  }
  const double m = model.totalMass();
  data.mass = Scalar(m);
  const Vector3 r_G = data.mc_sub[0] / m;  // base origin -> CoM, world
  data.com = p_WB + r_G;
  data.I_com = data.I_sub[0];
  const Scalar rG2 = r_G.squaredNorm();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) data.I_com(i, j) += m * (r_G(i) * r_G(j));
    data.I_com(i, i) -= m * rG2;
  }
  auto& A = data.Ag;
  A.template block<3, 3>(0, 0) = Matrix3::Identity() * data.mass;
  A.template block<3, 3>(0, 3) = skew(r_G) * Scalar(-m);
  A.template block<3, 3>(3, 0).setZero();
  A.template block<3, 3>(3, 3) = data.I_com;
  for (int b = 1; b < model.numBodies(); ++b) {
    const Vector3 a_W = data.oMi[b].R * model.jointAxis(b);
    const Vector3 r_j = data.oMi[b].p - p_WB;
    const Vector3 linear = a_W.cross(data.mc_sub[b] - r_j * model.subtreeMass(b));
    A.template block<3, 1>(0, jointIndexOfBody(b)) = linear;
    A.template block<3, 1>(3, jointIndexOfBody(b)) =
        data.I_sub[b] * a_W - data.mc_sub[b].cross(a_W.cross(r_j)) - r_G.cross(linear);
  }
  return A;
}

/// Centroidal momentum h = A(q) v = [m v_com; L_com] (6, world) at @p q (nq), @p v (nv); also
/// fills data.Ag. @return data.hg.
template <typename Scalar, typename ConfigVector, typename TangentVector>
const Vector6Tpl<Scalar>& centroidalMomentum(const RobotModel& model, RobotDataTpl<Scalar>& data,
                                             const Eigen::MatrixBase<ConfigVector>& q,
                                             const Eigen::MatrixBase<TangentVector>& v) {
  internal::checkVelocitySize<Scalar>(model, v);
  centroidalMomentumMatrix(model, data, q);
  data.hg.setZero();
  for (int i = 0; i < model.nv(); ++i) data.hg += data.Ag.col(i) * v(i);
  return data.hg;
}

/// A_b = A.leftCols(6) (6x6) of the last centroidalMomentumMatrix call.
template <typename Scalar>
Eigen::Block<const Eigen::Matrix<Scalar, 6, Eigen::Dynamic>, 6, 6, true> baseMomentumMatrix(
    const RobotDataTpl<Scalar>& data) {
  return data.Ag.template leftCols<6>();
}

/// A_j = A.rightCols(nj) (6 x nj) of the last centroidalMomentumMatrix call.
template <typename Scalar>
Eigen::Block<const Eigen::Matrix<Scalar, 6, Eigen::Dynamic>, 6, Eigen::Dynamic, true>
jointMomentumMatrix(const RobotModel& model, const RobotDataTpl<Scalar>& data) {
  return data.Ag.rightCols(model.nj());
}

/// [v_WB; omega_WB] = A_b^-1 (h - A_j v_j) (6) from the last centroidalMomentumMatrix call,
/// for momentum @p h (6, [m v_com; L_com], world) and joint velocities @p v_j (nj). Uses the
/// block structure of A_b: omega = I_com^-1 (h_ang - ...), v = h_lin'/m + r_BG x omega.
template <typename Scalar, typename MomentumVector, typename JointVector>
Vector6Tpl<Scalar> computeBaseTwistFromMomentum(const RobotModel& model,
                                                const RobotDataTpl<Scalar>& data,
                                                const Eigen::MatrixBase<MomentumVector>& h,
                                                const Eigen::MatrixBase<JointVector>& v_j) {
  static_assert(std::is_same_v<typename MomentumVector::Scalar, Scalar> &&
                    std::is_same_v<typename JointVector::Scalar, Scalar>,
                "h and v_j must have the scalar type of the RobotDataTpl");
  checkSize("h", h.size(), 6, "h = [m v_com (3); L_com (3)], world");
  internal::checkDimension("v_j", v_j.size(), model.nj(), "nj", "joint velocities, leg order");
  Vector6Tpl<Scalar> rhs = h;
  for (int j = 0; j < model.nj(); ++j) rhs -= data.Ag.col(6 + j) * v_j(j);
  const Vector3Tpl<Scalar> r_BG = data.com - data.oMi[0].p;
  Vector6Tpl<Scalar> twist;
  // I_com is symmetric positive definite (3x3): closed-form inverse, AD friendly.
  const Vector3Tpl<Scalar> omega = data.I_com.inverse() * rhs.template tail<3>();
  twist.template head<3>() = rhs.template head<3>() / data.mass + r_BG.cross(omega);
  twist.template tail<3>() = omega;
  return twist;
}

/// centroidalMomentumMatrix(q) followed by computeBaseTwistFromMomentum(h, v_j) (6).
template <typename Scalar, typename ConfigVector, typename MomentumVector, typename JointVector>
Vector6Tpl<Scalar> baseTwistFromMomentum(const RobotModel& model, RobotDataTpl<Scalar>& data,
                                         const Eigen::MatrixBase<ConfigVector>& q,
                                         const Eigen::MatrixBase<MomentumVector>& h,
                                         const Eigen::MatrixBase<JointVector>& v_j) {
  centroidalMomentumMatrix(model, data, q);
  return computeBaseTwistFromMomentum(model, data, h, v_j);
}

// Scalar = double with Eigen::VectorXd arguments is compiled once in the core
// (src/model/algorithms.cpp, which defines LEGGED_NMPC_MODEL_EXPLICIT_INSTANTIATION to hide
// these declarations): callers with exactly these types link to that copy instead of
// instantiating the bodies. Other argument types (AD scalars, fixed-size vectors, blocks)
// instantiate in the caller; so do (compute)baseTwistFromMomentum, whose callers pass
// fixed-size h and block v_j.
#ifndef LEGGED_NMPC_MODEL_EXPLICIT_INSTANTIATION
extern template const Vector3Tpl<double>& centerOfMass<double, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&);
extern template const Vector3Tpl<double>& centerOfMass<double, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&);
extern template const Eigen::Matrix<double, 6, Eigen::Dynamic>&
centroidalMomentumMatrix<double, Eigen::VectorXd>(const RobotModel&, RobotDataTpl<double>&,
                                                  const Eigen::MatrixBase<Eigen::VectorXd>&);
extern template const Vector6Tpl<double>&
centroidalMomentum<double, Eigen::VectorXd, Eigen::VectorXd>(
    const RobotModel&, RobotDataTpl<double>&, const Eigen::MatrixBase<Eigen::VectorXd>&,
    const Eigen::MatrixBase<Eigen::VectorXd>&);
#endif

}  // namespace legged_nmpc
