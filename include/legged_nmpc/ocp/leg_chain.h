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
#include <Eigen/Geometry>  // cross products
#include <array>
#include <cmath>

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
inline Eigen::Matrix3d legJointRotation(const Eigen::Vector3d& axis, double angle) {
  const double s = std::sin(angle), c = std::cos(angle), t = 1.0 - c;
  const double x = axis(0), y = axis(1), z = axis(2);
  const double tx = t * x, ty = t * y, tz = t * z;
  Eigen::Matrix3d R;
  R << tx * x + c, tx * y - s * z, tx * z + s * y,  //
      tx * y + s * z, ty * y + c, ty * z - s * x,   //
      tx * z - s * y, ty * z + s * x, tz * z + c;
  return R;
}

namespace detail {
/// e if @p axis is +e_e or -e_e exactly (e = 0, 1, 2), else -1.
inline int coordinateAxis(const Eigen::Vector3d& axis) {
  for (int e = 0; e < 3; ++e) {
    if (std::abs(axis(e)) == 1.0 && axis((e + 1) % 3) == 0.0 && axis((e + 2) % 3) == 0.0) {
      return e;
    }
  }
  return -1;
}
}  // namespace detail

/// Kinematics of the leg at joint angles @p q (3): link poses, joint axes/origins, foot point
/// and its Jacobian, all in the base frame.
inline void legChainKinematics(const LegChain& leg, const Eigen::Vector3d& q, LegChainData* d) {
  // Joint 0 hangs from the base (identity pose), so its placement is used as is.
  Eigen::Matrix3d R_joint = leg.R_PJ[0];
  Eigen::Vector3d p = leg.p_PJ[0];
  for (int i = 0; i < 3; ++i) {
    if (i > 0) {
      const Eigen::Matrix3d& R = d->R_BL[i - 1];
      p.noalias() += R * leg.p_PJ[i];
      R_joint.noalias() = R * leg.R_PJ[i];
    }
    const Eigen::Vector3d& axis = leg.axis_J[i];
    const int e = detail::coordinateAxis(axis);
    if (e >= 0) {
      // A joint about ±e_e (ANYmal's are all e_x): R_joint Rot(±e_e, q) only mixes the other
      // two columns of R_joint, 12 multiplications instead of building Rot and a 3x3 product.
      const double angle = axis(e) > 0.0 ? q(i) : -q(i);
      const double sn = std::sin(angle), cs = std::cos(angle);
      const int b = (e + 1) % 3, c = (e + 2) % 3;
      d->a[i] = axis(e) * R_joint.col(e);
      d->R_BL[i].col(e) = R_joint.col(e);
      d->R_BL[i].col(b) = cs * R_joint.col(b) + sn * R_joint.col(c);
      d->R_BL[i].col(c) = cs * R_joint.col(c) - sn * R_joint.col(b);
    } else {
      d->a[i].noalias() = R_joint * axis;
      d->R_BL[i].noalias() = R_joint * legJointRotation(axis, q(i));
    }
    d->o[i] = p;
    d->t[i] = p.cross(d->a[i]);
  }
  d->p_BF.noalias() = p + d->R_BL[2] * leg.p_LF;
  for (int i = 0; i < 3; ++i) d->J_BF.col(i) = d->a[i].cross(d->p_BF - d->o[i]);
}

/// Subtree mass properties about O and the leg momentum matrix. Requires legChainKinematics().
inline void legChainComposites(const LegChain& leg, LegChainData* d) {
  double m = 0.0;
  Eigen::Vector3d M = Eigen::Vector3d::Zero();
  Eigen::Matrix3d Theta = Eigen::Matrix3d::Zero();
  for (int i = 2; i >= 0; --i) {
    const Inertia& link = leg.links[i];
    const Eigen::Vector3d p_com = d->o[i] + d->R_BL[i] * link.com;
    const Eigen::Matrix3d S = skew(p_com);
    m += link.mass;
    M += link.mass * p_com;
    Theta.noalias() += d->R_BL[i] * link.I_c * d->R_BL[i].transpose();
    Theta.noalias() -= link.mass * S * S;
    d->mass_sub[i] = m;
    d->first_moment_sub[i] = M;
    d->inertia_sub[i] = Theta;
    // I_i^c S_i = [Θ a + M × t; m t + a × M].
    d->momentum_matrix.template block<3, 1>(0, i) = Theta * d->a[i] + M.cross(d->t[i]);
    d->momentum_matrix.template block<3, 1>(3, i) = m * d->t[i] + d->a[i].cross(M);
  }
}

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
inline Eigen::Matrix<double, 6, 3> legChainMomentumDerivative(const LegChainData& d,
                                                              const Eigen::Vector3d& v) {
  Eigen::Matrix<double, 6, 3> out;
  Eigen::Vector3d w_parent = Eigen::Vector3d::Zero();  // V_{<i} = [w_parent; v_parent]
  Eigen::Vector3d v_parent = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& a = d.a[i];
    const Eigen::Vector3d& t = d.t[i];
    const double m = d.mass_sub[i];
    const Eigen::Vector3d& M = d.first_moment_sub[i];
    const Eigen::Matrix3d& Theta = d.inertia_sub[i];
    // f = Σ_{j≥i} v_j I_j^c S_j + I_i^c V_{<i}
    Eigen::Vector3d n = Theta * w_parent + M.cross(v_parent);
    Eigen::Vector3d f = m * v_parent + w_parent.cross(M);
    for (int j = i; j < 3; ++j) {
      n += v(j) * d.momentum_matrix.template block<3, 1>(0, j);
      f += v(j) * d.momentum_matrix.template block<3, 1>(3, j);
    }
    // S_i ×* f = [a × n + t × f; a × f]
    Eigen::Vector3d dn = a.cross(n) + t.cross(f);
    Eigen::Vector3d df = a.cross(f);
    // − I_i^c (S_i × V_{<i}), S × V = [a × w; a × v + t × w]
    const Eigen::Vector3d cw = a.cross(w_parent);
    const Eigen::Vector3d cv = a.cross(v_parent) + t.cross(w_parent);
    dn -= Theta * cw + M.cross(cv);
    df -= m * cv + cw.cross(M);
    out.template block<3, 1>(0, i) = dn;
    out.template block<3, 1>(3, i) = df;
    w_parent += v(i) * a;
    v_parent += v(i) * t;
  }
  return out;
}

/// ∂(J_BF v)/∂q (3×3) for joint rates @p v (3): the derivative of the foot velocity relative to
/// the base. Requires legChainKinematics().
inline Eigen::Matrix3d legChainFootVelocityDerivative(const LegChainData& d,
                                                      const Eigen::Vector3d& v) {
  Eigen::Matrix3d out;
  Eigen::Vector3d w_parent = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d downstream = Eigen::Vector3d::Zero();
    for (int j = i; j < 3; ++j) downstream += v(j) * d.J_BF.col(j);
    // Columns j ≥ i rotate with joint i; for j < i only the foot point moves.
    out.col(i) = d.a[i].cross(downstream) + w_parent.cross(d.J_BF.col(i));
    w_parent += v(i) * d.a[i];
  }
  return out;
}

}  // namespace legged_nmpc
