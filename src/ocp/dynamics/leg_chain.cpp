// Compiled once in the core: the leg kinematics are only called from the centroidal dynamics
// (src/ocp/centroidal_dynamics.cpp), where GCC did not inline them anyway (they are too large);
// legChainInertiaDerivative, small and called per joint in its loops, stays inline.
#include "legged_nmpc/ocp/dynamics/leg_chain.h"

#include <Eigen/Geometry>  // cross products
#include <cmath>

namespace legged_nmpc {

namespace detail {
namespace {
/// e if @p axis is +e_e or -e_e exactly (e = 0, 1, 2), else -1.
int coordinateAxis(const Eigen::Vector3d& axis) {
  for (int e = 0; e < 3; ++e) {
    if (std::abs(axis(e)) == 1.0 && axis((e + 1) % 3) == 0.0 && axis((e + 2) % 3) == 0.0) {
      return e;
    }
  }
  return -1;
}
}  // namespace
}  // namespace detail

Eigen::Matrix3d legJointRotation(const Eigen::Vector3d& axis, double angle) {
  const double s = std::sin(angle), c = std::cos(angle), t = 1.0 - c;
  const double x = axis(0), y = axis(1), z = axis(2);
  const double tx = t * x, ty = t * y, tz = t * z;
  Eigen::Matrix3d R;
  R << tx * x + c, tx * y - s * z, tx * z + s * y,  //
      tx * y + s * z, ty * y + c, ty * z - s * x,   //
      tx * z - s * y, ty * z + s * x, tz * z + c;
  return R;
}

void legChainKinematics(const LegChain& leg, const Eigen::Vector3d& q, LegChainData* d) {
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

void legChainComposites(const LegChain& leg, LegChainData* d) {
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

Eigen::Matrix<double, 6, 3> legChainMomentumDerivative(const LegChainData& d,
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

Eigen::Matrix3d legChainFootVelocityDerivative(const LegChainData& d, const Eigen::Vector3d& v) {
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
