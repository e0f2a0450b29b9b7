#pragma once
/// @file scenario.h
/// A closed-loop scenario (issue 5's format): what the runner simulates, parsed and validated
/// completely before anything is constructed, so a run never starts half-configured.
///
/// ```yaml
/// duration: 20.0                 # s of simulated time (the only required key)
/// seed: 1                        # sensor-noise seed
/// commands:                      # piecewise constant, applied from time t
///   - {t: 0.0, gait: stance, vx: 0.0, vy: 0.0, wz: 0.0}
///   - {t: 2.0, gait: trot, vx: 0.5}          # omitted velocity components are 0
/// pushes:                        # world-frame force on the base
///   - {t: 10.0, duration: 0.2, force: [0.0, 100.0, 0.0]}
/// model_mismatch: {base_mass_add: 0.0}       # kg added in the simulator only
/// floor_friction: 0.8
/// sensor_noise: false           # true: the sensor model of config/anymal_c/sensors.yaml;
///                                # {scale: 2.0}: on, with every error scaled by 2 (>= 0)
/// estimator: invariant_ekf       # invariant_ekf | linear_kf | ground_truth (absent: default)
/// mpc: {rate_hz: 100, sqp_iterations: 1, latency_ms: 10, dynamics: srbd,
///       friction_coefficient: 0.5}
/// ```
/// A command entry without `gait` keeps the gait requested before; velocities are in the
/// heading frame (forward, lateral, yaw rate). Absent optional keys keep the defaults of the
/// settings files (mpc.yaml, task.yaml, the simulator's SimSettings). `floor_friction` is the
/// simulated floor; `mpc.friction_coefficient` is the μ_c the MPC's friction cone assumes
/// (task.yaml's friction_cone.friction_coefficient): on a floor more slippery than μ_c the plan
/// asks for forces the floor cannot give, so tell the MPC, as one would on a real robot.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {

/// One entry of `commands`.
struct ScenarioCommand {
  double t = 0.0;    ///< s, from when the entry applies
  std::string gait;  ///< gait to request at t ("" = keep the gait)
  double vx = 0.0;   ///< forward velocity (m/s, heading frame)
  double vy = 0.0;   ///< lateral velocity (m/s, heading frame)
  double wz = 0.0;   ///< yaw rate (rad/s)
  /// True if any velocity component is non-zero.
  bool moving() const { return vx != 0.0 || vy != 0.0 || wz != 0.0; }
};

/// One entry of `pushes`.
struct ScenarioPush {
  double t = 0.0;                                  ///< s, start
  double duration = 0.0;                           ///< s (> 0)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< N, world frame, at the base CoM
};

/// Overrides of the MPC's settings (absent = the settings files): what the scenario's `mpc:`
/// map sets, and where it lands.
struct ScenarioMpcOverrides {
  std::optional<double> rate_hz;        ///< MpcSettings::rate_hz
  std::optional<int> sqp_iterations;    ///< MpcSettings::sqp.max_iterations (per update)
  std::optional<double> latency_ms;     ///< MpcSettings::latency_ms (and latency_mode fixed)
  std::optional<std::string> dynamics;  ///< "srbd" | "full": TaskSettings::centroidal_model
  std::optional<double> friction_coefficient;  ///< μ_c of the MPC's friction cone (> 0)
};

/// The names `estimator:` accepts.
inline const std::vector<std::string>& scenarioEstimatorNames() {
  static const std::vector<std::string> names = {"invariant_ekf", "linear_kf", "ground_truth"};
  return names;
}

/// A parsed, validated scenario.
struct Scenario {
  std::string source;   ///< file (or origin) it was read from
  std::string name;     ///< file stem ("trot_forward")
  double duration = 0.0;  ///< s (> 0)
  int seed = 1;
  std::vector<ScenarioCommand> commands;  ///< sorted by t (validated non-decreasing)
  std::vector<ScenarioPush> pushes;
  double base_mass_add = 0.0;            ///< kg (model_mismatch)
  std::optional<double> floor_friction;  ///< absent = the simulator's default
  /// `sensor_noise: true` or a map `{scale: s}`: the simulator's sensor model is on.
  bool sensor_noise = false;
  /// The map's `scale` (finite, >= 0; 1 for `true`): multiplies every std / density of the
  /// sensor model (SimNoiseSettings::scale). Meaningless while sensor_noise is false.
  double sensor_noise_scale = 1.0;
  /// `estimator:` one of scenarioEstimatorNames(); "" (absent) = the default of the
  /// estimator settings.
  std::string estimator;
  ScenarioMpcOverrides mpc;

  /// The command entry in force at @p t (the last with entry.t ≤ t), nullptr before the first.
  const ScenarioCommand* commandAt(double t) const;
};

/// Parses @p root strictly: unknown keys, wrong types, bad sizes, non-finite or out-of-range
/// values (duration ≤ 0, decreasing or out-of-range command times, a gait not in
/// @p known_gaits, push duration ≤ 0, friction ≤ 0, rate_hz outside (0, 1000], iterations < 1,
/// latency < 0, dynamics other than srbd/full, friction_coefficient ≤ 0, sensor_noise neither
/// a boolean nor {scale: s ≥ 0}, an estimator not in scenarioEstimatorNames()) throw ConfigError
/// naming the file and the key.
/// @p known_gaits empty = gait names are not checked.
Scenario parseScenario(const ConfigNode& root, const std::vector<std::string>& known_gaits);
/// parseScenario(ConfigNode::loadFile(path), known_gaits).
Scenario loadScenario(const std::string& path, const std::vector<std::string>& known_gaits);

}  // namespace legged_nmpc
