#pragma once
/// @file robot_data.h
/// The workspace of the rigid-body algorithms: every buffer is allocated once in the
/// constructor; the algorithms (kinematics.h, rnea.h, crba.h, centroidal.h) only write into it.
/// Templated on the scalar so that the same algorithms run with an AD scalar, e.g.
/// Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>> (fixed N: no heap allocation either).

#include <Eigen/Core>
#include <vector>

#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/model/spatial.h"

namespace legged_nmpc {

/// Per-model workspace; results are read from here (the algorithms return const references).
template <typename Scalar_>
class RobotDataTpl {
 public:
  using Scalar = Scalar_;
  using Vector3 = Vector3Tpl<Scalar>;
  using Matrix3 = Matrix3Tpl<Scalar>;
  using Vector6 = Vector6Tpl<Scalar>;
  using Matrix6 = Matrix6Tpl<Scalar>;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Matrix6X = Eigen::Matrix<Scalar, 6, Eigen::Dynamic>;
  using SE3 = SE3Tpl<Scalar>;
  using Inertia = InertiaTpl<Scalar>;

  explicit RobotDataTpl(const RobotModel& model);

  // --- kinematics (forwardKinematics) ---
  std::vector<SE3> liMi;  ///< per body: body frame in the parent body frame (base: in world)
  std::vector<SE3> oMi;   ///< per body: body frame in world (R_WB_i, p_WB_i)
  std::vector<Vector6> v;  ///< per body: twist [v; w] in its own frame (if computed with v)
  std::vector<Vector6> a;  ///< per body: spatial acceleration, own frame (rnea; incl. -gravity)
  std::vector<Vector6> f;  ///< per body: force [f; n] transmitted by its joint, own frame (rnea)
  std::vector<Inertia> Ycrb;  ///< per body: composite inertia of its subtree, own frame (crba)
  /// per body, world axes, relative to the base origin p_WB (centroidalMomentumMatrix):
  std::vector<Vector3> mc_sub;  ///< first mass moment of the subtree, sum m_k (c_k - p_WB) (3)
  std::vector<Matrix3> I_sub;   ///< rotational inertia of the subtree about p_WB (3x3)

  // --- feet (footPositions / footJacobians) ---
  std::vector<Vector3> p_WF;   ///< per leg: foot position in world (3)
  std::vector<Matrix6X> J_WF;  ///< per leg: [v_F; w_F] (world) = J_WF v (6 x nv)
  std::vector<Matrix3> J_leg;  ///< per leg: d v_F / d v_j of that leg's 3 joints (3x3)
  /// per leg: dJ_WF/dt v = [classical linear acceleration; angular acceleration] of the foot
  /// (world) when a = 0 (footBiasAccelerations) (6)
  std::vector<Vector6> a_WF_bias;

  // --- dynamics ---
  VectorX tau;  ///< rnea: generalized forces dual to v (nv); base part [force_W; torque_W at p_WB]
  VectorX nle;  ///< nonLinearEffects: b(q, v) = C(q, v) v + g(q) (nv)
  VectorX g;    ///< computeGeneralizedGravity: g(q) (nv)
  MatrixX M;    ///< crba: joint-space inertia matrix in v coordinates (nv x nv, symmetric)

  // --- centroidal (centerOfMass / centroidalMomentumMatrix) ---
  Scalar mass = Scalar(0);       ///< total mass (kg)
  Vector3 com = Vector3::Zero();   ///< p_WCoM (3)
  Vector3 vcom = Vector3::Zero();  ///< CoM velocity, world (3; centerOfMass with v)
  Matrix3 I_com = Matrix3::Zero();  ///< locked inertia about the CoM, world axes (3x3)
  Matrix6X Ag;                      ///< centroidal momentum matrix h = Ag v (6 x nv)
  Vector6 hg = Vector6::Zero();     ///< centroidal momentum [m v_com; L_com] (world) (6)
};

// Defined outside the class body (so not implicitly inline): for Scalar = double, callers then
// link to the copy compiled in the core instead of instantiating it (extern template below).
template <typename Scalar_>
RobotDataTpl<Scalar_>::RobotDataTpl(const RobotModel& model)
    : liMi(model.numBodies()),
      oMi(model.numBodies()),
      v(model.numBodies(), Vector6::Zero()),
      a(model.numBodies(), Vector6::Zero()),
      f(model.numBodies(), Vector6::Zero()),
      Ycrb(model.numBodies()),
      mc_sub(model.numBodies(), Vector3::Zero()),
      I_sub(model.numBodies(), Matrix3::Zero()),
      p_WF(model.numLegs(), Vector3::Zero()),
      J_WF(model.numLegs(), Matrix6X::Zero(6, model.nv())),
      J_leg(model.numLegs(), Matrix3::Zero()),
      a_WF_bias(model.numLegs(), Vector6::Zero()),
      tau(VectorX::Zero(model.nv())),
      nle(VectorX::Zero(model.nv())),
      g(VectorX::Zero(model.nv())),
      M(MatrixX::Zero(model.nv(), model.nv())),
      Ag(Matrix6X::Zero(6, model.nv())) {}

/// The double-precision workspace.
using RobotData = RobotDataTpl<double>;

// RobotDataTpl<double> is compiled once in the core (src/model/algorithms.cpp, which defines
// LEGGED_NMPC_MODEL_EXPLICIT_INSTANTIATION to hide this declaration); other scalars (AD)
// instantiate in the caller.
#ifndef LEGGED_NMPC_MODEL_EXPLICIT_INSTANTIATION
extern template class RobotDataTpl<double>;
#endif

}  // namespace legged_nmpc
