/// @file scenario.cpp
/// Strict scenario reader (scenario.h): every value is checked here, before the runner builds
/// anything, and every error names the file and the key.

#include "legged_nmpc/runner/scenario.h"
#include "legged_nmpc/common/config.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace legged_nmpc {
namespace {

std::string stem(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = name.find_last_of('.');
  return dot == std::string::npos ? name : name.substr(0, dot);
}

void requirePositive(const ConfigNode& node, const std::string& key, double value) {
  if (!(value > 0.0)) {
    throw ConfigError(node.where(key) + ": must be > 0, got " + std::to_string(value));
  }
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

const ScenarioCommand* Scenario::commandAt(double t) const {
  const ScenarioCommand* current = nullptr;
  for (const ScenarioCommand& c : commands) {
    if (c.t <= t) current = &c;
  }
  return current;
}

Scenario parseScenario(const ConfigNode& root, const std::vector<std::string>& known_gaits) {
  if (!root.isMap()) {
    throw ConfigError(root.where() + ": a scenario must be a map with at least 'duration'");
  }
  root.expectKeys({"duration", "seed", "commands", "pushes", "model_mismatch", "floor_friction",
                   "sensor_noise", "estimator", "mpc"});
  Scenario s;
  s.source = root.file();
  s.name = stem(root.file());
  s.duration = root.get<double>("duration");
  requirePositive(root, "duration", s.duration);
  s.seed = root.getOptional<int>("seed", 1);
  if (s.seed < 0) throw ConfigError(root.where("seed") + ": must be >= 0");

  if (root.has("commands")) {
    const ConfigNode list = root.child("commands");
    if (!list.isSequence()) {
      throw ConfigError(list.where() + ": expected a sequence of {t, gait, vx, vy, wz}");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const ConfigNode entry = list.at(i);
      if (!entry.isMap()) throw ConfigError(entry.where() + ": expected a map {t, gait, ...}");
      entry.expectKeys({"t", "gait", "vx", "vy", "wz"});
      ScenarioCommand c;
      c.t = entry.get<double>("t");
      if (!(c.t >= 0.0 && c.t < s.duration)) {  // at t = duration it would never act
        throw ConfigError(entry.where("t") + ": must be in [0, duration = " +
                          std::to_string(s.duration) + "), got " + std::to_string(c.t));
      }
      if (!s.commands.empty() && c.t < s.commands.back().t) {
        throw ConfigError(entry.where("t") + ": command times must not decrease (" +
                          std::to_string(c.t) + " after " + std::to_string(s.commands.back().t) +
                          ")");
      }
      c.gait = entry.getOptional<std::string>("gait", "");
      if (entry.has("gait") && c.gait.empty()) {
        throw ConfigError(entry.where("gait") + ": empty gait name");
      }
      if (!c.gait.empty() && !known_gaits.empty() &&
          std::find(known_gaits.begin(), known_gaits.end(), c.gait) == known_gaits.end()) {
        throw ConfigError(entry.where("gait") + ": unknown gait '" + c.gait +
                          "' (known: " + joined(known_gaits) + ")");
      }
      c.vx = entry.getOptional<double>("vx", 0.0);
      c.vy = entry.getOptional<double>("vy", 0.0);
      c.wz = entry.getOptional<double>("wz", 0.0);
      s.commands.push_back(c);
    }
  }

  if (root.has("pushes")) {
    const ConfigNode list = root.child("pushes");
    if (!list.isSequence()) {
      throw ConfigError(list.where() + ": expected a sequence of {t, duration, force}");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const ConfigNode entry = list.at(i);
      if (!entry.isMap()) throw ConfigError(entry.where() + ": expected a map {t, duration, force}");
      entry.expectKeys({"t", "duration", "force"});
      ScenarioPush p;
      p.t = entry.get<double>("t");
      if (!(p.t >= 0.0 && p.t < s.duration)) {
        throw ConfigError(entry.where("t") + ": must be in [0, duration = " +
                          std::to_string(s.duration) + "), got " + std::to_string(p.t));
      }
      p.duration = entry.get<double>("duration");
      requirePositive(entry, "duration", p.duration);
      // The runner applies pushes in list order and the simulator holds one at a time (a new
      // push replaces the one in progress): a push listed out of order or overlapping the
      // previous one would be delayed or cut short without a word.
      if (!s.pushes.empty()) {
        const ScenarioPush& prev = s.pushes.back();
        if (p.t < prev.t + prev.duration - 1e-9) {  // touching pushes are fine
          throw ConfigError(entry.where("t") + ": starts at " + std::to_string(p.t) +
                            " s, before the previous push ends (" + std::to_string(prev.t) +
                            " + " + std::to_string(prev.duration) +
                            " s); list pushes in time order, one at a time");
        }
      }
      p.force = entry.getVector("force", 3);
      s.pushes.push_back(p);
    }
  }

  if (root.has("model_mismatch")) {
    const ConfigNode mm = root.child("model_mismatch");
    if (!mm.isMap()) throw ConfigError(mm.where() + ": expected a map {base_mass_add}");
    mm.expectKeys({"base_mass_add"});
    s.base_mass_add = mm.getOptional<double>("base_mass_add", 0.0);
  }
  if (root.has("floor_friction")) {
    s.floor_friction = root.get<double>("floor_friction");
    requirePositive(root, "floor_friction", *s.floor_friction);
  }
  if (root.has("sensor_noise")) {
    const ConfigNode noise = root.child("sensor_noise");
    if (noise.isMap()) {  // {scale: s}: on, scaled
      noise.expectKeys({"scale"});
      s.sensor_noise = true;
      s.sensor_noise_scale = noise.get<double>("scale");  // finite, or an error naming the key
      if (!(s.sensor_noise_scale >= 0.0)) {
        throw ConfigError(noise.where("scale") + ": must be >= 0, got " +
                          std::to_string(s.sensor_noise_scale));
      }
    } else {
      try {
        s.sensor_noise = noise.as<bool>();
      } catch (const ConfigError&) {
        throw ConfigError(noise.where() + ": expected true, false or a map {scale: s >= 0}, got '" +
                          (noise.isScalar() ? noise.yaml().Scalar() : std::string("a sequence")) +
                          "'");
      }
    }
  }
  if (root.has("estimator")) {
    s.estimator = root.get<std::string>("estimator");
    const std::vector<std::string>& names = scenarioEstimatorNames();
    if (std::find(names.begin(), names.end(), s.estimator) == names.end()) {
      throw ConfigError(root.where("estimator") + ": unknown estimator '" + s.estimator +
                        "' (expected one of: " + joined(names) + ")");
    }
  }

  if (root.has("mpc")) {
    const ConfigNode mpc = root.child("mpc");
    if (!mpc.isMap()) {
      throw ConfigError(mpc.where() + ": expected a map {rate_hz, sqp_iterations, latency_ms, "
                        "dynamics, friction_coefficient}");
    }
    mpc.expectKeys(
        {"rate_hz", "sqp_iterations", "latency_ms", "dynamics", "friction_coefficient"});
    if (mpc.has("rate_hz")) {
      const double rate = mpc.get<double>("rate_hz");
      if (!(rate > 0.0 && rate <= 1000.0)) {
        throw ConfigError(mpc.where("rate_hz") + ": must be in (0, 1000] Hz, got " +
                          std::to_string(rate));
      }
      s.mpc.rate_hz = rate;
    }
    if (mpc.has("sqp_iterations")) {
      const int it = mpc.get<int>("sqp_iterations");
      if (it < 1) throw ConfigError(mpc.where("sqp_iterations") + ": must be >= 1");
      s.mpc.sqp_iterations = it;
    }
    if (mpc.has("latency_ms")) {
      const double latency = mpc.get<double>("latency_ms");
      if (!(latency >= 0.0)) throw ConfigError(mpc.where("latency_ms") + ": must be >= 0");
      s.mpc.latency_ms = latency;
    }
    if (mpc.has("dynamics")) {
      const std::string d = mpc.get<std::string>("dynamics");
      if (d != "srbd" && d != "full") {
        throw ConfigError(mpc.where("dynamics") + ": expected 'srbd' or 'full', got '" + d + "'");
      }
      s.mpc.dynamics = d;
    }
    if (mpc.has("friction_coefficient")) {
      s.mpc.friction_coefficient = mpc.get<double>("friction_coefficient");
      requirePositive(mpc, "friction_coefficient", *s.mpc.friction_coefficient);
    }
  }
  return s;
}

Scenario loadScenario(const std::string& path, const std::vector<std::string>& known_gaits) {
  return parseScenario(ConfigNode::loadFile(path), known_gaits);
}

}  // namespace legged_nmpc
