#pragma once
/// @file sim_settings.h
/// Settings of the MuJoCo simulator wrapper (MujocoSim): the scenario knobs of docs/architecture.md
/// (floor friction, added base mass, sensor model, actuation delay) and the model checks.
/// An aggregate with documented defaults; loadSimSettings() reads it strictly from YAML.

#include <cstdint>
#include <string>

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {

/// Error model of one IMU triad (the gyro or the accelerometer), the same on each of its three
/// axes, in the IMU frame. "u" is the unit of the measurand: rad/s for the gyro, m/s^2 for the
/// accelerometer. Every value is >= 0 (0 switches that error off). The reading of sample k is
///
///     y_k = truth_k + b_k + (noise_density / sqrt(T)) w_k,       w_k ~ N(0, I)
///     b_0 ~ N(0, initial_bias_std^2 I)  (drawn once per seed, at reset)
///     b_k = b_{k-1} + bias_random_walk sqrt(T) n_k,               n_k ~ N(0, I)
///
/// with T = timestep * imu_rate_divider the IMU sample period (the discretization of a
/// continuous white noise and random walk of those densities; Kalibr's IMU noise model).
struct SimImuTriadNoise {
  /// White-noise density (u / sqrt(Hz)), e.g. the angular / velocity random walk of a datasheet.
  double noise_density = 0.0;
  /// Density of the bias random walk (u / s / sqrt(Hz) = u / sqrt(s)): after t seconds the bias
  /// has moved by bias_random_walk * sqrt(t) (1 sigma per axis).
  double bias_random_walk = 0.0;
  /// Standard deviation of the constant initial bias b_0 (u), per axis.
  double initial_bias_std = 0.0;
};

/// The simulator's sensor model (used when SimSettings::sensor_noise is on): what the IMU and
/// the joint drives report, with errors of the kind and size real ones have. The defaults are
/// the values of config/anymal_c/sensors.yaml (which documents their source: an Epson
/// M-G365-class tactical-grade MEMS IMU, 18-bit joint encoders); load that file with
/// loadSensorModel(). The ground truth stays clean; every random draw is seeded (noise_seed).
struct SimNoiseSettings {
  SimImuTriadNoise gyro{2.33e-5, 5.8e-7, 2.0e-5};           ///< rad/s based
  SimImuTriadNoise accelerometer{4.17e-4, 9.8e-6, 1.96e-2};  ///< m/s^2 based
  /// The IMU takes a new sample every imu_rate_divider simulator steps (1 = every 1 kHz step),
  /// at the steps 0, d, 2d, ... after a reset; in between, the reading holds the last sample
  /// (SimSensors::imu_new is false). 1 ... 1000.
  int imu_rate_divider = 1;
  /// Joint encoder: the reported position is quantized to this resolution (rad, 0 = none),
  /// after its white noise (so readings lie on the encoder's grid, as a real one's do).
  double joint_position_resolution = 2.3968e-5;
  double joint_position_noise = 2.4e-5;  ///< rad, std of the white noise on each position
  double joint_velocity_noise = 0.01;    ///< rad/s, std of the white noise on each velocity
  double joint_torque_noise = 0.1;       ///< N m, std of the white noise on each drive torque
  /// Multiplies every standard deviation and density above and the encoder resolution
  /// (>= 0; 0 = perfect sensors, 2 = twice the errors). Not a key of sensors.yaml: a
  /// scenario sets it (`sensor_noise: {scale: 2.0}`).
  double scale = 1.0;
};

/// Reads a sensor model file (config/anymal_c/sensors.yaml): the map
///
///     imu: {rate_divider, gyro: {noise_density, bias_random_walk, initial_bias_std},
///           accelerometer: {noise_density, bias_random_walk, initial_bias_std}}
///     joint_encoders: {position_resolution, position_noise, velocity_noise}
///     joint_torques: {noise}
///
/// Every key is required; an unknown, missing or malformed key, or a negative / non-finite
/// value, throws ConfigError naming the file and the key. scale is 1 (see SimNoiseSettings).
SimNoiseSettings loadSensorModel(const std::string& sensors_yaml);
/// The same for a node (the root of such a file, or a map inside another file).
SimNoiseSettings loadSensorModel(const ConfigNode& node);

/// The control step of the whole loop (s): the simulator's time step (the scene MJCF's
/// <option timestep>), the rate of the WBC and the state estimator, the unit in which the MPC
/// period, delays and pushes are counted. The ROS nodes' step, and SimSettings' default.
inline constexpr double kControlTimestep = 0.001;

/// Settings of MujocoSim. Every field has a default; loadSimSettings() overrides any subset.
struct SimSettings {
  /// The scene MJCF used by MujocoSim(const SimSettings&); relative paths are taken relative to
  /// the working directory (loadSimSettings resolves them relative to the YAML file instead).
  std::string scene_path = "urdf/scene.xml";
  /// The MJCF's <option timestep> must equal this (s); the controller runs at this rate and the
  /// delay/push durations are counted in steps of it. Checked at construction (exact to 1e-12).
  double expected_timestep = kControlTimestep;
  /// Sliding friction coefficient of every robot-floor contact. MuJoCo mixes the friction of
  /// the two geoms of a contact (the higher-priority geom's, or the maximum of both), so it is
  /// written into the floor AND into every robot collision geom. Must be > 0.
  double floor_friction = 0.8;
  /// Mass added to the base body in the simulator only (kg, may be negative but must leave a
  /// positive mass). The base CoM is kept and its rotational inertia is scaled by the mass
  /// ratio (a uniformly denser base), so the controller's model is wrong by exactly this.
  double base_mass_add = 0.0;
  /// Applies the sensor model (noise.*) to the IMU, encoder and drive-torque readings. Off:
  /// the readings are the ground truth (no noise, no bias, no quantization); the IMU still
  /// samples every noise.imu_rate_divider steps (a rate, not an error).
  bool sensor_noise = false;
  SimNoiseSettings noise;  ///< the sensor model, used when sensor_noise is true
  /// Seed of the sensor model's random draws; reset() re-seeds (and redraws the initial IMU
  /// biases), so a reset simulation repeats exactly.
  std::uint64_t noise_seed = 1;
  /// The torque applied during step k is the command given at step k - actuation_delay_steps
  /// (zero before the first command). At the 1 kHz default timestep, steps = milliseconds.
  int actuation_delay_steps = 0;
  /// A foot is "in contact" when the summed normal force of its contacts exceeds this (N).
  double contact_force_threshold = 1.0;
};

/// Reads SimSettings from a YAML map. Every key is optional (absent = the default above):
/// scene_path, expected_timestep, floor_friction, base_mass_add, sensor_noise, noise_seed,
/// actuation_delay_steps, contact_force_threshold, and noise: the map of loadSensorModel()
/// (the same keys, each optional here: absent = the SimNoiseSettings default) plus `scale`.
/// Unknown keys, wrong types and out-of-range values throw ConfigError naming file and key.
/// A relative scene_path is resolved relative to the directory of node.file().
SimSettings loadSimSettings(const ConfigNode& node);

/// Throws std::invalid_argument naming the field if a value is out of range (negative noise,
/// negative delay, an IMU rate divider outside 1 ... 1000, non-finite numbers, ...).
/// MujocoSim's constructor calls it.
void validateSimSettings(const SimSettings& settings);

}  // namespace legged_nmpc
