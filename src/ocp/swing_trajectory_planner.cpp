#include "legged_nmpc/ocp/swing_trajectory_planner.h"

#include <cmath>

namespace legged_nmpc {

SwingTrajectorySettings loadSwingTrajectorySettings(const ConfigNode& node) {
  node.expectKeys({"liftoff_velocity", "touchdown_velocity", "swing_height", "swing_time_scale",
                   "touchdown_after_horizon", "position_error_gain"});
  SwingTrajectorySettings settings;
  settings.liftoff_velocity = node.get<double>("liftoff_velocity");
  settings.touchdown_velocity = node.get<double>("touchdown_velocity");
  settings.swing_height = node.get<double>("swing_height");
  settings.swing_time_scale = node.get<double>("swing_time_scale");
  settings.touchdown_after_horizon = node.get<double>("touchdown_after_horizon");
  settings.position_error_gain = node.get<double>("position_error_gain");
  if (!(settings.swing_height >= 0.0)) {
    throw ConfigError(node.where("swing_height") + ": must be >= 0 (m)");
  }
  if (!(settings.swing_time_scale > 0.0)) {
    throw ConfigError(node.where("swing_time_scale") + ": must be > 0 (s)");
  }
  if (!(settings.touchdown_after_horizon > 0.0)) {
    throw ConfigError(node.where("touchdown_after_horizon") + ": must be > 0 (s)");
  }
  if (!(settings.position_error_gain >= 0.0) || !std::isfinite(settings.position_error_gain)) {
    throw ConfigError(node.where("position_error_gain") + ": must be a finite number >= 0 (1/s)");
  }
  return settings;
}

}  // namespace legged_nmpc
