#include "legged_nmpc/ocp/relaxed_barrier.h"

#include <cmath>
#include <stdexcept>

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {

RelaxedBarrier::RelaxedBarrier(const RelaxedBarrierSettings& settings)
    : mu_(settings.mu), delta_(settings.delta) {
  if (!(mu_ > 0.0) || !std::isfinite(mu_)) {
    throw std::invalid_argument("RelaxedBarrier: mu must be a finite number > 0");
  }
  if (!(delta_ > 0.0) || !std::isfinite(delta_)) {
    throw std::invalid_argument("RelaxedBarrier: delta must be a finite number > 0");
  }
  log_delta_ = std::log(delta_);
}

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
