#pragma once
/// @file euler_zyx_derivatives.h
/// Closed-form derivatives of the ZYX Euler maps that the centroidal dynamics needs (its ∂f/∂θ),
/// complementing model/euler_zyx.h.
///
/// θ = (ψ yaw, ϑ pitch, φ roll), R_WB = Rz(ψ) Ry(ϑ) Rx(φ).
///  * Rotation: ∂R/∂θ_k = [e_k]× R with e_k the k-th column of E_W(θ) (R = Rz Ry Rx, and each
///    factor rotates about an axis that is e_k in world coordinates). Hence, for a fixed vector x,
///    ∂(R x)/∂θ = −[R x]× E_W and ∂(Rᵀ y)/∂θ = Rᵀ [y]× E_W.
///  * Base-frame angular velocity: ω_B = E_B(θ) θ̇ with E_B = Rᵀ E_W =
///        [[ −sϑ,     0,   1 ],
///         [ cϑ sφ,  cφ,   0 ],
///         [ cϑ cφ, −sφ,   0 ]]       (independent of yaw),
///    and θ̇ = E_B⁻¹ ω_B:  a = sφ ω_y + cφ ω_z,  b = cφ ω_y − sφ ω_z,
///        ψ̇ = a / cϑ,   ϑ̇ = b,   φ̇ = ω_x + tϑ a.
///    Working with ω_B rather than ω_W keeps the yaw out of E and keeps the base-frame inertia
///    constant under yaw, which is why the centroidal dynamics uses this form.
/// All maps are singular at pitch = ±π/2 (gimbal lock), which a walking robot never reaches.

#include <Eigen/Core>
#include <cmath>

#include "legged_nmpc/model/spatial.h"

namespace legged_nmpc {

/// E_B(θ): ω_B = E_B θ̇, the base-frame angular velocity from the ZYX Euler rates (3×3).
inline Eigen::Matrix3d angularVelocityMapBaseZyx(const Eigen::Vector3d& theta) {
  const double cy = std::cos(theta(1)), sy = std::sin(theta(1));
  const double cx = std::cos(theta(2)), sx = std::sin(theta(2));
  Eigen::Matrix3d E;
  E << -sy, 0.0, 1.0,  //
      cy * sx, cx, 0.0,  //
      cy * cx, -sx, 0.0;
  return E;
}

/// E_B(θ)⁻¹: θ̇ = E_B⁻¹ ω_B (3×3).
inline Eigen::Matrix3d inverseAngularVelocityMapBaseZyx(const Eigen::Vector3d& theta) {
  const double cy = std::cos(theta(1)), sy = std::sin(theta(1));
  const double cx = std::cos(theta(2)), sx = std::sin(theta(2));
  const double inv_cy = 1.0 / cy;
  const double ty = sy * inv_cy;
  Eigen::Matrix3d Einv;
  Einv << 0.0, sx * inv_cy, cx * inv_cy,  //
      0.0, cx, -sx,                         //
      1.0, ty * sx, ty * cx;
  return Einv;
}

/// θ̇ = E_B(θ)⁻¹ ω_B (3) without forming the matrix.
inline Eigen::Vector3d eulerZyxRatesFromBaseAngularVelocity(const Eigen::Vector3d& theta,
                                                            const Eigen::Vector3d& omega_B) {
  const double cy = std::cos(theta(1)), sy = std::sin(theta(1));
  const double cx = std::cos(theta(2)), sx = std::sin(theta(2));
  const double a = sx * omega_B(1) + cx * omega_B(2);
  const double b = cx * omega_B(1) - sx * omega_B(2);
  return {a / cy, b, omega_B(0) + sy / cy * a};
}

/// ∂θ̇/∂θ at fixed ω_B, for θ̇ = E_B(θ)⁻¹ ω_B (3×3; the yaw column is zero).
inline Eigen::Matrix3d eulerZyxRatesFromBaseAngularVelocityJacobian(
    const Eigen::Vector3d& theta, const Eigen::Vector3d& omega_B) {
  const double cy = std::cos(theta(1)), sy = std::sin(theta(1));
  const double cx = std::cos(theta(2)), sx = std::sin(theta(2));
  const double a = sx * omega_B(1) + cx * omega_B(2);
  const double b = cx * omega_B(1) - sx * omega_B(2);  // = ∂a/∂φ; ∂b/∂φ = −a
  const double inv_cy = 1.0 / cy;
  const double inv_cy2 = inv_cy * inv_cy;
  Eigen::Matrix3d D;
  D << 0.0, a * sy * inv_cy2, b * inv_cy,  //
      0.0, 0.0, -a,                          //
      0.0, a * inv_cy2, sy * inv_cy * b;
  return D;
}

/// ∂(R_WB(θ) x)/∂θ for a fixed x, given x_W = R_WB x and E_W(θ): −[x_W]× E_W (3×3).
inline Eigen::Matrix3d rotatedVectorJacobianZyx(const Eigen::Vector3d& x_W,
                                                const Eigen::Matrix3d& E_W) {
  return -skew(x_W) * E_W;
}

/// ∂(R_WB(θ)ᵀ y)/∂θ for a fixed y, given R_WB and E_W(θ): R_WBᵀ [y]× E_W (3×3).
inline Eigen::Matrix3d inverseRotatedVectorJacobianZyx(const Eigen::Matrix3d& R_WB,
                                                       const Eigen::Vector3d& y_W,
                                                       const Eigen::Matrix3d& E_W) {
  return R_WB.transpose() * (skew(y_W) * E_W);
}

/// R_WB, E_W and E_B⁻¹ from a single evaluation of the six sines and cosines (the separate
/// functions above each recompute them; trigonometry is a visible part of a ~1 µs dynamics
/// evaluation), and ∂θ̇/∂θ from the same values.
class EulerZyxMaps {
 public:
  /// Evaluates the maps at @p theta = (yaw, pitch, roll).
  void compute(const Eigen::Vector3d& theta) {
    const double cz = std::cos(theta(0)), sz = std::sin(theta(0));
    cy_ = std::cos(theta(1));
    sy_ = std::sin(theta(1));
    cx_ = std::cos(theta(2));
    sx_ = std::sin(theta(2));
    R_WB_ << cz * cy_, cz * sy_ * sx_ - sz * cx_, cz * sy_ * cx_ + sz * sx_,  //
        sz * cy_, sz * sy_ * sx_ + cz * cx_, sz * sy_ * cx_ - cz * sx_,         //
        -sy_, cy_ * sx_, cy_ * cx_;
    E_W_ << 0.0, -sz, cz * cy_,  //
        0.0, cz, sz * cy_,       //
        1.0, 0.0, -sy_;
    const double inv_cy = 1.0 / cy_;
    const double ty = sy_ * inv_cy;
    E_B_inv_ << 0.0, sx_ * inv_cy, cx_ * inv_cy,  //
        0.0, cx_, -sx_,                             //
        1.0, ty * sx_, ty * cx_;
  }
  /// R_WB = Rz Ry Rx (3×3).
  const Eigen::Matrix3d& R_WB() const { return R_WB_; }
  /// E_W: ω_W = E_W θ̇ (3×3).
  const Eigen::Matrix3d& E_W() const { return E_W_; }
  /// E_B⁻¹: θ̇ = E_B⁻¹ ω_B (3×3).
  const Eigen::Matrix3d& E_B_inv() const { return E_B_inv_; }
  /// ∂θ̇/∂θ at fixed ω_B (3×3), as eulerZyxRatesFromBaseAngularVelocityJacobian.
  Eigen::Matrix3d ratesJacobian(const Eigen::Vector3d& omega_B) const {
    const double a = sx_ * omega_B(1) + cx_ * omega_B(2);
    const double b = cx_ * omega_B(1) - sx_ * omega_B(2);
    const double inv_cy = 1.0 / cy_;
    const double inv_cy2 = inv_cy * inv_cy;
    Eigen::Matrix3d D;
    D << 0.0, a * sy_ * inv_cy2, b * inv_cy,  //
        0.0, 0.0, -a,                          //
        0.0, a * inv_cy2, sy_ * inv_cy * b;
    return D;
  }

 private:
  double cy_ = 1.0, sy_ = 0.0, cx_ = 1.0, sx_ = 0.0;
  Eigen::Matrix3d R_WB_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d E_W_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d E_B_inv_ = Eigen::Matrix3d::Zero();
};

}  // namespace legged_nmpc
