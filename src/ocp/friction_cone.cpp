#include "legged_nmpc/ocp/friction_cone.h"

namespace legged_nmpc {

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
