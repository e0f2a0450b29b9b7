#pragma once
/// @file relaxed_barrier.h
/// The relaxed log-barrier of paper eq. (16), the penalty through which every inequality
/// constraint h(s, u) ≥ 0 enters the cost (friction cone, joint limits, force bounds):
///
///   B(z) = −μ ln z                                  z ≥ δ
///   B(z) = μ/2 · (((z − 2δ)/δ)² − 1) − μ ln δ        z < δ
///
/// The quadratic branch continues the logarithm with matching value, slope (−μ/δ) and
/// curvature (μ/δ²) at z = δ, so B is C² on all of R, strictly convex and strictly decreasing,
/// and finite for violated constraints (z ≤ 0) — the solver never sees an infinite cost.
/// Defaults μ = 0.1, δ = 5.0 (docs/method_notes.md note 2, docs/method_notes.md reference defaults; the paper's "0 < δ ≤ 1" is not
/// required, any δ > 0 works).

#include <cmath>
#include <stdexcept>

namespace legged_nmpc {

class ConfigNode;

/// Parameters of the relaxed barrier.
struct RelaxedBarrierSettings {
  double mu = 0.1;     ///< barrier weight μ > 0
  double delta = 5.0;  ///< relaxation distance δ > 0 (in the unit of the constraint)
};

/// Reads RelaxedBarrierSettings strictly from @p node (keys mu, delta; both required, > 0).
/// Throws ConfigError naming the file and the key.
RelaxedBarrierSettings loadRelaxedBarrierSettings(const ConfigNode& node);

/// Value and first two derivatives of B at one point.
struct BarrierExpansion {
  double value = 0.0;   ///< B(z)
  double first = 0.0;   ///< B'(z) < 0
  double second = 0.0;  ///< B''(z) > 0
};

/// B(z) of eq. (16) with its derivatives. Cheap, allocation-free, never throws after
/// construction.
class RelaxedBarrier {
 public:
  /// Throws std::invalid_argument unless μ > 0 and δ > 0. Inline: built per constraint set, and
  /// with constant settings the compiler folds ln δ and the branch constants.
  explicit RelaxedBarrier(const RelaxedBarrierSettings& settings = {})
      : mu_(settings.mu), delta_(settings.delta) {
    if (!(mu_ > 0.0) || !std::isfinite(mu_)) {
      throw std::invalid_argument("RelaxedBarrier: mu must be a finite number > 0");
    }
    if (!(delta_ > 0.0) || !std::isfinite(delta_)) {
      throw std::invalid_argument("RelaxedBarrier: delta must be a finite number > 0");
    }
    log_delta_ = std::log(delta_);
  }

  /// B(z).
  double value(double z) const {
    if (z >= delta_) return -mu_ * std::log(z);
    const double r = (z - 2.0 * delta_) / delta_;
    return 0.5 * mu_ * (r * r - 1.0) - mu_ * log_delta_;
  }
  /// B'(z).
  double derivative(double z) const {
    return z >= delta_ ? -mu_ / z : mu_ * (z - 2.0 * delta_) / (delta_ * delta_);
  }
  /// B''(z).
  double secondDerivative(double z) const {
    return z >= delta_ ? mu_ / (z * z) : mu_ / (delta_ * delta_);
  }
  /// B, B', B'' together.
  BarrierExpansion expansion(double z) const {
    return {value(z), derivative(z), secondDerivative(z)};
  }

  /// μ.
  double mu() const { return mu_; }
  /// δ.
  double delta() const { return delta_; }

 private:
  double mu_;
  double delta_;
  double log_delta_;
};

}  // namespace legged_nmpc
