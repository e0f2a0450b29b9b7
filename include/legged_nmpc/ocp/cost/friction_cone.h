#pragma once
/// @file friction_cone.h
/// Soft contact-force constraints of a stance foot, penalized by the relaxed barrier (eq. 16).
///
/// Friction cone, paper eq. (9) with docs/method_notes.md note 2 (the regularization ε sits inside the root):
///
///   h(f) = μ_c f_z − sqrt(f_x² + f_y² + ε) ≥ 0,     μ_c = 0.5, ε = 25 N²,
///
/// f = the force the ground applies ON the robot, world frame, flat ground (normal = e_z).
/// ε makes h smooth at f_xy = 0 and keeps a margin: h ≥ 0 needs f_z ≥ sqrt(ε)/μ_c = 10 N.
///
///   ∇h  = (−f_x/r, −f_y/r, μ_c),  r = sqrt(f_x² + f_y² + ε)
///   ∇²h = −1/r³ · [[f_y² + ε, −f_x f_y, 0], [−f_x f_y, f_x² + ε, 0], [0, 0, 0]]  (⪯ 0: h is
///         concave)
///
/// Quadratic model of the penalty φ(f) = B(h(f)) for the LQ approximation:
///   value B(h), gradient B'(h) ∇h, and the Hessian
///   * kGaussNewton (paper eq. 23, the default):  ∇hᵀ B''(h) ∇h, rank one, PSD;
///   * kExact:  ∇hᵀ B''(h) ∇h + B'(h) ∇²h. Also PSD here — B' < 0 and ∇²h ⪯ 0, so the added
///     term is ⪰ 0 (this is the convexity argument of paper §4.1.2: B convex decreasing of a
///     concave h is convex). It adds the cone's curvature in the tangential directions, which the
///     rank-one Gauss-Newton term lacks, at no risk to the QP's convexity; the reference toolbox
///     also includes this term for its friction cone. Choose it per call.
///
/// NormalForceBounds are the box f_min ≤ f_z ≤ f_max of eq. (10) (docs/method_notes.md note 1: min 0, max 10·m·g
/// as a loose bound); they are linear in f, so Gauss-Newton is exact for them.

#include <Eigen/Core>
#include <cmath>

#include "legged_nmpc/ocp/cost/relaxed_barrier.h"

namespace legged_nmpc {

class ConfigNode;

/// Parameters of the friction cone.
struct FrictionConeSettings {
  double friction_coefficient = 0.5;  ///< μ_c > 0 (docs/method_notes.md note 2; class default of the toolbox 0.7)
  double regularization = 25.0;       ///< ε > 0 inside the square root (N²)
};

/// Reads FrictionConeSettings strictly from @p node (keys friction_coefficient,
/// regularization; both required, > 0). Throws ConfigError naming the file and the key.
FrictionConeSettings loadFrictionConeSettings(const ConfigNode& node);

/// Which Hessian the barrier's quadratic model uses (see the file comment).
enum class BarrierCurvature {
  kGaussNewton,  ///< ∇hᵀ B'' ∇h (paper eq. 23)
  kExact,        ///< ∇hᵀ B'' ∇h + B' ∇²h
};

/// Quadratic model of a scalar function of one contact force f (3):
/// φ(f + δf) ≈ value + gradientᵀ δf + ½ δfᵀ hessian δf.
struct ForceQuadraticModel {
  double value = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  ///< ∂φ/∂f (3)
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();   ///< (3×3), symmetric PSD
};

/// The regularized friction cone h(f) ≥ 0 of one stance foot and its barrier penalty.
class FrictionCone {
 public:
  /// Throws std::invalid_argument unless μ_c > 0 and ε > 0 (and the barrier's μ, δ > 0).
  explicit FrictionCone(const FrictionConeSettings& settings = {},
                        const RelaxedBarrierSettings& barrier = {});

  /// h(f) = μ_c f_z − sqrt(f_x² + f_y² + ε) (N); ≥ 0 inside the cone.
  double value(const Eigen::Vector3d& f) const { return mu_c_ * f.z() - radius(f); }
  /// ∇h(f) (3).
  Eigen::Vector3d gradient(const Eigen::Vector3d& f) const {
    const double r = radius(f);
    return Eigen::Vector3d(-f.x() / r, -f.y() / r, mu_c_);
  }
  /// ∇²h(f) (3×3), negative semidefinite.
  Eigen::Matrix3d hessian(const Eigen::Vector3d& f) const {
    const double r = radius(f);
    const double c = -1.0 / (r * r * r);
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    H(0, 0) = c * (f.y() * f.y() + eps_);
    H(1, 1) = c * (f.x() * f.x() + eps_);
    H(0, 1) = H(1, 0) = -c * f.x() * f.y();
    return H;
  }

  /// Penalty B(h(f)).
  double barrierValue(const Eigen::Vector3d& f) const { return barrier_.value(value(f)); }
  /// Quadratic model of B(h(f)) w.r.t. f: value, B'(h)∇h and the Hessian chosen by
  /// @p curvature. Allocation-free.
  ForceQuadraticModel barrierModel(
      const Eigen::Vector3d& f,
      BarrierCurvature curvature = BarrierCurvature::kGaussNewton) const {
    const double r = radius(f);
    const double h = mu_c_ * f.z() - r;
    const BarrierExpansion b = barrier_.expansion(h);
    const Eigen::Vector3d dh(-f.x() / r, -f.y() / r, mu_c_);
    ForceQuadraticModel model;
    model.value = b.value;
    model.gradient = b.first * dh;
    model.hessian = b.second * dh * dh.transpose();
    if (curvature == BarrierCurvature::kExact) model.hessian += b.first * hessian(f);
    return model;
  }

  /// μ_c.
  double friction_coefficient() const { return mu_c_; }
  /// ε (N²).
  double regularization() const { return eps_; }
  /// The barrier.
  const RelaxedBarrier& barrier() const { return barrier_; }

 private:
  double radius(const Eigen::Vector3d& f) const {
    return std::sqrt(f.x() * f.x() + f.y() * f.y() + eps_);
  }

  double mu_c_;
  double eps_;
  RelaxedBarrier barrier_;
};

/// Soft bounds f_min ≤ f_z ≤ f_max on the normal force of a stance foot (eq. 10), each through
/// the relaxed barrier: B(f_z − f_min) + B(f_max − f_z). An infinite bound is skipped.
class NormalForceBounds {
 public:
  /// Throws std::invalid_argument unless f_min < f_max (and the barrier's μ, δ > 0).
  NormalForceBounds(double min_force, double max_force, const RelaxedBarrierSettings& barrier = {});

  /// Penalty B(f_z − f_min) + B(f_max − f_z).
  double barrierValue(const Eigen::Vector3d& f) const { return barrierModel(f).value; }
  /// Quadratic model of the penalty w.r.t. f (exact: the bounds are linear in f).
  ForceQuadraticModel barrierModel(const Eigen::Vector3d& f) const;

  /// f_min (N).
  double min_force() const { return min_; }
  /// f_max (N).
  double max_force() const { return max_; }

 private:
  double min_;
  double max_;
  RelaxedBarrier barrier_;
};

}  // namespace legged_nmpc
