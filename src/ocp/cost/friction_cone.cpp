#include "legged_nmpc/ocp/cost/friction_cone.h"

#include <cmath>
#include <stdexcept>

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {

FrictionCone::FrictionCone(const FrictionConeSettings& settings,
                           const RelaxedBarrierSettings& barrier)
    : mu_c_(settings.friction_coefficient), eps_(settings.regularization), barrier_(barrier) {
  if (!(mu_c_ > 0.0) || !std::isfinite(mu_c_)) {
    throw std::invalid_argument("FrictionCone: friction_coefficient must be a finite number > 0");
  }
  if (!(eps_ > 0.0) || !std::isfinite(eps_)) {
    throw std::invalid_argument("FrictionCone: regularization must be a finite number > 0");
  }
}

NormalForceBounds::NormalForceBounds(double min_force, double max_force,
                                     const RelaxedBarrierSettings& barrier)
    : min_(min_force), max_(max_force), barrier_(barrier) {
  if (!(min_ < max_)) {
    throw std::invalid_argument("NormalForceBounds: min_force must be < max_force");
  }
}

ForceQuadraticModel NormalForceBounds::barrierModel(const Eigen::Vector3d& f) const {
  ForceQuadraticModel model;
  if (std::isfinite(min_)) {
    const BarrierExpansion b = barrier_.expansion(f.z() - min_);
    model.value += b.value;
    model.gradient.z() += b.first;
    model.hessian(2, 2) += b.second;
  }
  if (std::isfinite(max_)) {
    const BarrierExpansion b = barrier_.expansion(max_ - f.z());
    model.value += b.value;
    model.gradient.z() -= b.first;
    model.hessian(2, 2) += b.second;
  }
  return model;
}

FrictionConeSettings loadFrictionConeSettings(const ConfigNode& node) {
  node.expectKeys({"friction_coefficient", "regularization"});
  FrictionConeSettings settings;
  settings.friction_coefficient = node.get<double>("friction_coefficient");
  settings.regularization = node.get<double>("regularization");
  if (!(settings.friction_coefficient > 0.0)) {
    throw ConfigError(node.where("friction_coefficient") + ": must be > 0");
  }
  if (!(settings.regularization > 0.0)) {
    throw ConfigError(node.where("regularization") + ": must be > 0 (N^2)");
  }
  return settings;
}

}  // namespace legged_nmpc
