/// @file mpc_settings.cpp
/// Strict reader of config/anymal_c/mpc.yaml (mpc_settings.h).

#include "legged_nmpc/mpc/mpc_settings.h"
#include "legged_nmpc/common/config.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "legged_nmpc/ocp/task_settings.h"

namespace legged_nmpc {

const char* to_string(LatencyMode mode) {
  switch (mode) {
    case LatencyMode::kFixed: return "fixed";
    case LatencyMode::kMeasured: return "measured";
  }
  return "unknown";
}

LatencyMode parseLatencyMode(const std::string& name) {
  if (name == "fixed") return LatencyMode::kFixed;
  if (name == "measured") return LatencyMode::kMeasured;
  throw std::invalid_argument("unknown latency mode '" + name + "' (known: fixed, measured)");
}

void MpcSettings::validate() const {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0 && rate_hz <= 1000.0)) {
    throw std::invalid_argument("MpcSettings: rate_hz = " + std::to_string(rate_hz) +
                                " must be in (0, 1000] (the loop runs at 1 kHz)");
  }
  try {
    sqp.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("MpcSettings: sqp: ") + e.what());
  }
  if (initial_sqp_iterations < 1) {
    throw std::invalid_argument("MpcSettings: initial_sqp_iterations must be >= 1");
  }
  if (!(std::isfinite(latency_ms) && latency_ms >= 0.0)) {
    throw std::invalid_argument("MpcSettings: latency_ms must be finite and >= 0");
  }
  if (initial_gait.empty()) throw std::invalid_argument("MpcSettings: initial_gait is empty");
  if (!(std::isfinite(gait_switch_lead_time) && gait_switch_lead_time >= 0.0)) {
    throw std::invalid_argument("MpcSettings: gait_switch_lead_time = " +
                                std::to_string(gait_switch_lead_time) +
                                " must be finite and >= 0 (s)");
  }
  if (!(command_acceleration.linear > 0.0)) {
    throw std::invalid_argument("MpcSettings: command_acceleration.linear = " +
                                std::to_string(command_acceleration.linear) +
                                " must be > 0 (m/s^2)");
  }
  if (!(command_acceleration.yaw > 0.0)) {
    throw std::invalid_argument("MpcSettings: command_acceleration.yaw = " +
                                std::to_string(command_acceleration.yaw) +
                                " must be > 0 (rad/s^2)");
  }
  const ExternalForceEstimate& f = external_force_estimate;
  if (!(f.gain >= 0.0 && f.gain <= 1.0)) {
    throw std::invalid_argument("MpcSettings: external_force_estimate.gain = " +
                                std::to_string(f.gain) + " must be in [0, 1]");
  }
  if (!(f.max_horizontal >= 0.0 && std::isfinite(f.max_horizontal))) {
    throw std::invalid_argument("MpcSettings: external_force_estimate.max_horizontal = " +
                                std::to_string(f.max_horizontal) + " must be >= 0 (N)");
  }
  if (!(f.max_vertical >= 0.0 && std::isfinite(f.max_vertical))) {
    throw std::invalid_argument("MpcSettings: external_force_estimate.max_vertical = " +
                                std::to_string(f.max_vertical) + " must be >= 0 (N)");
  }
}

namespace {

// The finite number @p key of @p node, which must be > 0 (@p unit for the message).
double positive(const ConfigNode& node, const std::string& key, const std::string& unit) {
  const double value = node.get<double>(key);
  if (!(value > 0.0)) {
    throw ConfigError(node.where(key) + ": " + std::to_string(value) + " must be > 0 (" + unit +
                      "; 0 does not switch the limit off, it would freeze the command)");
  }
  return value;
}

}  // namespace

long MpcSettings::periodSteps(double dt) const {
  return std::max<long>(1, std::lround(1.0 / (rate_hz * dt)));
}

MpcSettings loadMpcSettings(const ConfigNode& node) {
  node.expectKeys({"rate_hz", "sqp", "initial_sqp_iterations", "latency_mode", "latency_ms",
                   "initial_gait", "gait_switch_lead_time", "command_acceleration",
                   "external_force_estimate"});
  MpcSettings s;
  s.rate_hz = node.get<double>("rate_hz");
  s.sqp = loadSqpSettings(node.child("sqp"));
  s.initial_sqp_iterations = node.get<int>("initial_sqp_iterations");
  s.latency_ms = node.get<double>("latency_ms");
  s.initial_gait = node.get<std::string>("initial_gait");
  s.gait_switch_lead_time = node.get<double>("gait_switch_lead_time");
  const ConfigNode acceleration = node.child("command_acceleration");
  acceleration.expectKeys({"linear", "yaw"});
  s.command_acceleration.linear = positive(acceleration, "linear", "m/s^2");
  s.command_acceleration.yaw = positive(acceleration, "yaw", "rad/s^2");
  const ConfigNode estimate = node.child("external_force_estimate");
  estimate.expectKeys({"gain", "max_horizontal", "max_vertical"});
  const auto inRange = [&estimate](const std::string& key, double lo, double hi) {
    const double value = estimate.get<double>(key);
    if (!(value >= lo && value <= hi)) {
      throw ConfigError(estimate.where(key) + ": " + std::to_string(value) + " must be in [" +
                        std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return value;
  };
  s.external_force_estimate.gain = inRange("gain", 0.0, 1.0);
  s.external_force_estimate.max_horizontal = inRange("max_horizontal", 0.0, 1e4);
  s.external_force_estimate.max_vertical = inRange("max_vertical", 0.0, 1e4);
  try {
    s.latency_mode = parseLatencyMode(node.get<std::string>("latency_mode"));
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(node.where("latency_mode") + ": " + e.what());
  }
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(node.where() + ": " + e.what());
  }
  return s;
}

MpcSettings loadMpcSettings(const std::string& path) {
  return loadMpcSettings(ConfigNode::loadFile(path));
}

}  // namespace legged_nmpc
