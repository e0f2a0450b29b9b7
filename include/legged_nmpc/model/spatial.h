#pragma once
/// @file spatial.h
/// Spatial (6D) algebra for the rigid-body algorithms, templated on the scalar so that the
/// algorithms can be differentiated by automatic differentiation.
///
/// Conventions (as in Pinocchio):
///  * a motion (twist) m = [v; w] (6): linear part first, then angular; v is the velocity of
///    the point at the frame origin, both expressed in the frame;
///  * a force (wrench) f = [f; n] (6): force, then moment about the frame origin;
///  * an SE3Tpl M_AB = (R_AB, p_AB) is the pose of frame B in frame A; it maps B coordinates to
///    A coordinates (x_A = R_AB x_B + p_AB).
/// Every function works on fixed-size types only, so nothing here ever allocates.

#include <Eigen/Core>
#include <Eigen/Geometry>  // MatrixBase::cross is declared in Core but defined here
#include <cmath>

namespace legged_nmpc {

template <typename Scalar>
using Vector3Tpl = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar>
using Matrix3Tpl = Eigen::Matrix<Scalar, 3, 3>;
template <typename Scalar>
using Vector6Tpl = Eigen::Matrix<Scalar, 6, 1>;
template <typename Scalar>
using Matrix6Tpl = Eigen::Matrix<Scalar, 6, 6>;

/// [a]x: the 3x3 skew-symmetric matrix with [a]x b = a x b.
template <typename Derived>
Matrix3Tpl<typename Derived::Scalar> skew(const Eigen::MatrixBase<Derived>& a) {
  using Scalar = typename Derived::Scalar;
  Matrix3Tpl<Scalar> S;
  S << Scalar(0), -a(2), a(1),  //
      a(2), Scalar(0), -a(0),   //
      -a(1), a(0), Scalar(0);
  return S;
}

/// Spatial motion cross product m1 x m2 (Featherstone's crm), both 6 = [v; w].
template <typename Scalar>
Vector6Tpl<Scalar> crossMotion(const Vector6Tpl<Scalar>& m1, const Vector6Tpl<Scalar>& m2) {
  const Vector3Tpl<Scalar> v1 = m1.template head<3>(), w1 = m1.template tail<3>();
  const Vector3Tpl<Scalar> v2 = m2.template head<3>(), w2 = m2.template tail<3>();
  Vector6Tpl<Scalar> r;
  r.template head<3>() = w1.cross(v2) + v1.cross(w2);
  r.template tail<3>() = w1.cross(w2);
  return r;
}

/// Spatial force cross product m x* f (Featherstone's crf): m = [v; w], f = [f; n] (6 each).
template <typename Scalar>
Vector6Tpl<Scalar> crossForce(const Vector6Tpl<Scalar>& m, const Vector6Tpl<Scalar>& f) {
  const Vector3Tpl<Scalar> v = m.template head<3>(), w = m.template tail<3>();
  const Vector3Tpl<Scalar> lin = f.template head<3>(), ang = f.template tail<3>();
  Vector6Tpl<Scalar> r;
  r.template head<3>() = w.cross(lin);
  r.template tail<3>() = w.cross(ang) + v.cross(lin);
  return r;
}

/// A rigid transformation M_AB = (R_AB, p_AB): the pose of frame B in frame A.
template <typename Scalar>
struct SE3Tpl {
  Matrix3Tpl<Scalar> R = Matrix3Tpl<Scalar>::Identity();  ///< rotation R_AB (3x3)
  Vector3Tpl<Scalar> p = Vector3Tpl<Scalar>::Zero();      ///< origin of B in A (3)

  SE3Tpl() = default;
  SE3Tpl(const Matrix3Tpl<Scalar>& rotation, const Vector3Tpl<Scalar>& translation)
      : R(rotation), p(translation) {}

  static SE3Tpl Identity() { return SE3Tpl(); }

  /// The same transformation with another scalar type (double parameters -> AD scalar).
  template <typename NewScalar>
  SE3Tpl<NewScalar> cast() const {
    return SE3Tpl<NewScalar>(R.template cast<NewScalar>(), p.template cast<NewScalar>());
  }

  /// M_AC = M_AB * M_BC.
  SE3Tpl operator*(const SE3Tpl& M_BC) const { return SE3Tpl(R * M_BC.R, R * M_BC.p + p); }

  /// M_BA.
  SE3Tpl inverse() const {
    const Matrix3Tpl<Scalar> Rt = R.transpose();
    return SE3Tpl(Rt, -(Rt * p));
  }

  /// A point given in B, in A coordinates (3).
  template <typename Derived>
  Vector3Tpl<Scalar> actPoint(const Eigen::MatrixBase<Derived>& x_B) const {
    return R * x_B + p;
  }

  /// A motion given in B, in A coordinates: [R v + p x (R w); R w].
  template <typename Derived>
  Vector6Tpl<Scalar> actMotion(const Eigen::MatrixBase<Derived>& m_B) const {
    Vector6Tpl<Scalar> m_A;
    const Vector3Tpl<Scalar> w = R * m_B.template tail<3>();
    m_A.template head<3>() = R * m_B.template head<3>() + p.cross(w);
    m_A.template tail<3>() = w;
    return m_A;
  }

  /// A motion given in A, in B coordinates: [R^T (v - p x w); R^T w].
  template <typename Derived>
  Vector6Tpl<Scalar> actInvMotion(const Eigen::MatrixBase<Derived>& m_A) const {
    Vector6Tpl<Scalar> m_B;
    const Vector3Tpl<Scalar> w = m_A.template tail<3>();
    m_B.template head<3>() = R.transpose() * (m_A.template head<3>() - p.cross(w));
    m_B.template tail<3>() = R.transpose() * w;
    return m_B;
  }

  /// A force given in B (moment about B's origin), in A coordinates: [R f; R n + p x (R f)].
  template <typename Derived>
  Vector6Tpl<Scalar> actForce(const Eigen::MatrixBase<Derived>& f_B) const {
    Vector6Tpl<Scalar> f_A;
    const Vector3Tpl<Scalar> f = R * f_B.template head<3>();
    f_A.template head<3>() = f;
    f_A.template tail<3>() = R * f_B.template tail<3>() + p.cross(f);
    return f_A;
  }

  /// A force given in A, in B coordinates: [R^T f; R^T (n - p x f)].
  template <typename Derived>
  Vector6Tpl<Scalar> actInvForce(const Eigen::MatrixBase<Derived>& f_A) const {
    Vector6Tpl<Scalar> f_B;
    const Vector3Tpl<Scalar> f = f_A.template head<3>();
    f_B.template head<3>() = R.transpose() * f;
    f_B.template tail<3>() = R.transpose() * (f_A.template tail<3>() - p.cross(f));
    return f_B;
  }
};

using SE3 = SE3Tpl<double>;

/// Rotation by @p angle about the unit @p axis (Rodrigues: 1 + sin [a]x + (1 - cos) [a]x^2).
/// The axis is a model parameter (double); only the angle carries the scalar type.
template <typename Scalar>
Matrix3Tpl<Scalar> axisRotation(const Eigen::Vector3d& axis, const Scalar& angle) {
  using std::cos;
  using std::sin;
  const Scalar s = sin(angle), one_minus_c = Scalar(1) - cos(angle);
  const Eigen::Matrix3d K = skew(axis);
  const Eigen::Matrix3d K2 = K * K;
  Matrix3Tpl<Scalar> R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      R(r, c) = Scalar(r == c ? 1.0 : 0.0) + s * K(r, c) + one_minus_c * K2(r, c);
    }
  }
  return R;
}

/// Spatial inertia of a rigid body (or a composite of bodies): mass m, centre of mass c (3,
/// in the body frame) and rotational inertia I_c about the centre of mass (3x3, body axes).
template <typename Scalar>
struct InertiaTpl {
  Scalar mass = Scalar(0);                                 ///< m (kg)
  Vector3Tpl<Scalar> com = Vector3Tpl<Scalar>::Zero();     ///< c (m), body frame
  Matrix3Tpl<Scalar> I_c = Matrix3Tpl<Scalar>::Zero();     ///< about c (kg m^2), body axes

  InertiaTpl() = default;
  InertiaTpl(const Scalar& m, const Vector3Tpl<Scalar>& c, const Matrix3Tpl<Scalar>& inertia)
      : mass(m), com(c), I_c(inertia) {}

  static InertiaTpl Zero() { return InertiaTpl(); }

  template <typename NewScalar>
  InertiaTpl<NewScalar> cast() const {
    return InertiaTpl<NewScalar>(NewScalar(mass), com.template cast<NewScalar>(),
                                 I_c.template cast<NewScalar>());
  }

  /// Momentum h = I m of a body moving with twist m = [v; w]:
  /// linear m (v + w x c), angular (about the origin) I_c w + c x linear.
  template <typename Derived>
  Vector6Tpl<Scalar> operator*(const Eigen::MatrixBase<Derived>& motion) const {
    Vector6Tpl<Scalar> h;
    const Vector3Tpl<Scalar> w = motion.template tail<3>();
    const Vector3Tpl<Scalar> lin = mass * (motion.template head<3>() + w.cross(com));
    h.template head<3>() = lin;
    h.template tail<3>() = I_c * w + com.cross(lin);
    return h;
  }

  /// The inertia of the same body expressed in frame A, given M_AB (this inertia in B).
  InertiaTpl se3Action(const SE3Tpl<Scalar>& M_AB) const {
    return InertiaTpl(mass, M_AB.R * com + M_AB.p, M_AB.R * I_c * M_AB.R.transpose());
  }

  /// The composite of two inertias expressed in the same frame (parallel-axis theorem).
  InertiaTpl operator+(const InertiaTpl& other) const {
    const Scalar m = mass + other.mass;
    if (!(m > Scalar(0))) return InertiaTpl();
    const Vector3Tpl<Scalar> c = (mass * com + other.mass * other.com) / m;
    const Vector3Tpl<Scalar> d1 = com - c, d2 = other.com - c;
    // I about c = sum I_ci + m_i ( |d_i|^2 1 - d_i d_i^T ) = sum I_ci - m_i [d_i]x^2.
    const Matrix3Tpl<Scalar> S1 = skew(d1), S2 = skew(d2);
    return InertiaTpl(m, c, I_c + other.I_c - mass * (S1 * S1) - other.mass * (S2 * S2));
  }

  /// The 6x6 matrix [[m 1, -m [c]x], [m [c]x, I_c - m [c]x^2]] (motion [v;w] -> force [f;n]).
  Matrix6Tpl<Scalar> matrix() const {
    const Matrix3Tpl<Scalar> C = skew(com);
    Matrix6Tpl<Scalar> Y;
    Y.template topLeftCorner<3, 3>() = mass * Matrix3Tpl<Scalar>::Identity();
    Y.template topRightCorner<3, 3>() = -mass * C;
    Y.template bottomLeftCorner<3, 3>() = mass * C;
    Y.template bottomRightCorner<3, 3>() = I_c - mass * (C * C);
    return Y;
  }
};

using Inertia = InertiaTpl<double>;

}  // namespace legged_nmpc
