#include "legged_nmpc/ocp/reference/swing_trajectory_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {

SwingTrajectoryPlanner::SwingTrajectoryPlanner(const SwingTrajectorySettings& settings)
    : settings_(settings) {
  if (!(settings_.swing_time_scale > 0.0)) {
    throw std::invalid_argument("SwingTrajectorySettings::swing_time_scale must be > 0");
  }
  if (!(settings_.touchdown_after_horizon > 0.0)) {
    throw std::invalid_argument("SwingTrajectorySettings::touchdown_after_horizon must be > 0");
  }
  if (!(settings_.swing_height >= 0.0)) {
    throw std::invalid_argument("SwingTrajectorySettings::swing_height must be >= 0");
  }
  if (!(settings_.position_error_gain >= 0.0) || !std::isfinite(settings_.position_error_gain)) {
    throw std::invalid_argument(
        "SwingTrajectorySettings::position_error_gain must be a finite number >= 0");
  }
  for (auto& swings : swings_) swings.reserve(kReservedSwings);
  stance_heights_.fill(0.0);
}

void SwingTrajectoryPlanner::update(const ModeSchedule& schedule, double t0, double t1,
                                    const std::array<double, kNumLegs>& liftoff_heights,
                                    const std::array<double, kNumLegs>& ground_heights) {
  if (!(t1 >= t0)) {
    throw std::invalid_argument("SwingTrajectoryPlanner::update: t1 = " + std::to_string(t1) +
                                " is before t0 = " + std::to_string(t0));
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    std::vector<SwingPhase>& swings = swings_[leg];
    swings.clear();
    stance_heights_[leg] = liftoff_heights[leg];
    double z_liftoff = liftoff_heights[leg];
    double t = t0;
    while (t <= t1) {
      const LegPhase phase = schedule.legPhaseAt(leg, t);
      if (!phase.in_contact) {
        swings.push_back(makeSwing(phase, t0, t1, z_liftoff, ground_heights[leg]));
        z_liftoff = ground_heights[leg];
      }
      if (!phase.hasEnd()) break;
      t = phase.end_time;
    }
  }
}

const SwingPhase* SwingTrajectoryPlanner::swingAt(int leg, double t) const {
  const std::vector<SwingPhase>& swings = swings_[leg];
  // Last swing with liftoff_time ≤ t.
  auto it = std::upper_bound(
      swings.begin(), swings.end(), t,
      [](double time, const SwingPhase& swing) { return time < swing.liftoff_time; });
  if (it == swings.begin()) return nullptr;
  --it;
  return t <= it->touchdown_time ? &*it : nullptr;
}

double SwingTrajectoryPlanner::zReference(int leg, double t) const {
  if (const SwingPhase* swing = swingAt(leg, t)) return swing->height(t);
  return stanceHeight(leg, t);
}

double SwingTrajectoryPlanner::zVelocityReference(int leg, double t) const {
  if (const SwingPhase* swing = swingAt(leg, t)) return swing->velocity(t);
  return 0.0;
}

double SwingTrajectoryPlanner::apexTime(int leg, double t) const {
  if (const SwingPhase* swing = swingAt(leg, t)) return swing->apex_time;
  return std::numeric_limits<double>::quiet_NaN();
}

SwingPhase SwingTrajectoryPlanner::makeSwing(const LegPhase& phase, double t0, double t1,
                                             double z_liftoff, double z_ground) const {
  SwingPhase swing;
  swing.liftoff_scheduled = phase.hasStart();
  swing.touchdown_scheduled = phase.hasEnd();
  swing.liftoff_time = phase.hasStart() ? phase.start_time : t0;
  swing.touchdown_time =
      phase.hasEnd() ? phase.end_time
                     : std::max(t1, swing.liftoff_time) + settings_.touchdown_after_horizon;
  swing.apex_time = 0.5 * (swing.liftoff_time + swing.touchdown_time);
  swing.scaling =
      std::min(1.0, (swing.touchdown_time - swing.liftoff_time) / settings_.swing_time_scale);
  swing.liftoff_height = z_liftoff;
  swing.apex_height = z_liftoff + swing.scaling * settings_.swing_height;
  swing.touchdown_height = z_ground;
  swing.liftoff_velocity = swing.scaling * settings_.liftoff_velocity;
  swing.touchdown_velocity = swing.scaling * settings_.touchdown_velocity;
  return swing;
}

// Height of a foot in stance at t: the ground height after the last swing before t, the
// lift-off height before the first one.
double SwingTrajectoryPlanner::stanceHeight(int leg, double t) const {
  const std::vector<SwingPhase>& swings = swings_[leg];
  double z = stance_heights_[leg];
  for (const SwingPhase& swing : swings) {
    if (swing.touchdown_time > t) break;
    z = swing.touchdown_height;
  }
  return z;
}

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
