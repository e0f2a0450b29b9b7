#include "legged_nmpc/ocp/cost/relaxed_barrier.h"

#include <cmath>
#include <stdexcept>

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {

RelaxedBarrierSettings loadRelaxedBarrierSettings(const ConfigNode& node) {
  node.expectKeys({"mu", "delta"});
  RelaxedBarrierSettings settings;
  settings.mu = node.get<double>("mu");
  settings.delta = node.get<double>("delta");
  if (!(settings.mu > 0.0)) throw ConfigError(node.where("mu") + ": must be > 0");
  if (!(settings.delta > 0.0)) throw ConfigError(node.where("delta") + ": must be > 0");
  return settings;
}

}  // namespace legged_nmpc
