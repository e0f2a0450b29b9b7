#pragma once
/// @file leg_chain.h
/// One leg as a serial chain of three revolute joints on the base, and the base-frame quantities
/// of it that the centroidal dynamics needs, with their exact derivatives w.r.t. the leg's own
/// joint angles (each leg's bodies move only with that leg's joints, so every derivative here is
/// 3-wide instead of 12-wide — the structure that makes the centroidal Jacobians cheap).
///
/// Everything is expressed in the base frame B with the base origin O as reference point.
/// For joint i (0 = HAA, 1 = HFE, 2 = KFE) at q: axis a_i, origin o_i and the spatial motion
/// axis S_i = [a_i; t_i], t_i = o_i × a_i (angular first; t_i = velocity of the point at O).
/// The subtree of joint i (links i..2) has mass m_i^c, first moment M_i^c = Σ m_k p_k and
/// rotational inertia about O, Θ_i^c = Σ (I_k − m_k [p_k]×²); as a spatial inertia about O it
/// maps a motion [ω; v] to the momentum [Θ ω + M × v; m v + ω × M].
///
/// Derivative identities used (a rigid subtree rotating about joint i; Featherstone ch. 2):
///   ∂x/∂q_i = a_i × (x − o_i) for a point x downstream of i, ∂a_j/∂q_i = a_i × a_j (j ≥ i),
///   ∂Θ_leg/∂q_i = [a_i]× Θ_i^c − Θ_i^c [a_i]× − ([t_i]× [M_i^c]× + [M_i^c]× [t_i]×),
///   ∂(A_leg v)/∂q_i = S_i ×* (Σ_{j≥i} v_j I_j^c S_j + I_i^c V_{<i}) − I_i^c (S_i × V_{<i}),
///   with V_{<i} = Σ_{j<i} v_j S_j and ×*, × the spatial force / motion cross products.

#include <Eigen/Core>
#include <array>

#include "legged_nmpc/model/spatial.h"

namespace legged_nmpc {

/// Fixed parameters of one leg: three revolute joints in series, the first on the base.
/// Link i is the body moved by joint i (fixed-joint children already lumped into it); its frame
/// is the joint-i frame after the rotation q_i about axis_J[i].
struct LegChain {
  /// Rotation of joint frame i at q_i = 0 in its parent frame (base for i = 0, link i−1 else).
  std::array<Eigen::Matrix3d, 3> R_PJ{Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(),
                                      Eigen::Matrix3d::Identity()};
  /// Origin of joint frame i in its parent frame (m).
  std::array<Eigen::Vector3d, 3> p_PJ{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::Zero()};
  /// Unit joint axis in joint frame i.
  std::array<Eigen::Vector3d, 3> axis_J{Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                        Eigen::Vector3d::UnitY()};
  /// Mass properties of link i in link frame i.
  std::array<Inertia, 3> links{};
  /// Foot contact point in the frame of link 2 (m).
  Eigen::Vector3d p_LF = Eigen::Vector3d::Zero();
};

/// Evaluation of a LegChain at one joint configuration, base frame (workspace, no allocation).
struct LegChainData {
  std::array<Eigen::Matrix3d, 3> R_BL;   ///< orientation of link i
  std::array<Eigen::Vector3d, 3> o;      ///< joint origins o_i (m)
  std::array<Eigen::Vector3d, 3> a;      ///< joint axes a_i (unit)
  std::array<Eigen::Vector3d, 3> t;      ///< t_i = o_i × a_i
  Eigen::Vector3d p_BF;                  ///< foot position (m)
  Eigen::Matrix3d J_BF;                  ///< ∂p_BF/∂q_leg (3×3)
  // Filled by legChainComposites():
  std::array<double, 3> mass_sub{};                 ///< m_i^c (kg)
  std::array<Eigen::Vector3d, 3> first_moment_sub;  ///< M_i^c = Σ_{k≥i} m_k p_k (kg m)
  std::array<Eigen::Matrix3d, 3> inertia_sub;       ///< Θ_i^c about O (kg m²)
  /// Momentum of the leg per unit joint rate, about O: column i = I_i^c S_i, rows
  /// [angular (3); linear (3)] (6×3). The linear rows equal ∂M_0^c/∂q.
  Eigen::Matrix<double, 6, 3> momentum_matrix;
};

/// Rotation by @p angle about the unit axis @p axis: c 1 + s [a]× + (1 − c) a aᵀ, written out
/// (about 3× cheaper than forming [a]×² as the generic Rodrigues does).
Eigen::Matrix3d legJointRotation(const Eigen::Vector3d& axis, double angle);

/// Kinematics of the leg at joint angles @p q (3): link poses, joint axes/origins, foot point
/// and its Jacobian, all in the base frame.
void legChainKinematics(const LegChain& leg, const Eigen::Vector3d& q, LegChainData* d);

/// Subtree mass properties about O and the leg momentum matrix. Requires legChainKinematics().
void legChainComposites(const LegChain& leg, LegChainData* d);

/// ∂Θ_leg/∂q_i, the derivative of the leg's rotational inertia about O (3×3). Requires
/// legChainComposites().
inline Eigen::Matrix3d legChainInertiaDerivative(const LegChainData& d, int i) {
  const Eigen::Matrix3d A = skew(d.a[i]);
  const Eigen::Matrix3d T = skew(d.t[i]);
  const Eigen::Matrix3d Mx = skew(d.first_moment_sub[i]);
  const Eigen::Matrix3d& Theta = d.inertia_sub[i];
  return A * Theta - Theta * A - (T * Mx + Mx * T);
}

/// ∂(A_leg v)/∂q (6×3) for joint rates @p v (3), rows [angular about O; linear]. Requires
/// legChainComposites().
Eigen::Matrix<double, 6, 3> legChainMomentumDerivative(const LegChainData& d,
                                                       const Eigen::Vector3d& v);

/// ∂(J_BF v)/∂q (3×3) for joint rates @p v (3): the derivative of the foot velocity relative to
/// the base. Requires legChainKinematics().
Eigen::Matrix3d legChainFootVelocityDerivative(const LegChainData& d, const Eigen::Vector3d& v);

}  // namespace legged_nmpc
