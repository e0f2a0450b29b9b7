#pragma once
/// @file sim_settings.h
/// Settings of the MuJoCo simulator wrapper (MujocoSim): the scenario knobs of DESIGN.md §5
/// (floor friction, added base mass, sensor noise, actuation delay) and the model checks.
/// An aggregate with documented defaults; loadSimSettings() reads it strictly from YAML.

#include <cstdint>
#include <string>

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {

/// Standard deviations of the (optional) Gaussian sensor noise. Noise is added to what a real
/// robot measures (IMU and joint encoders) only; the ground truth stays clean. The defaults are
/// plausible per-sample (1 kHz) magnitudes for ANYmal's IMU and joint encoders.
struct SimNoiseSettings {
  double imu_orientation = 0.002;  ///< rad, per axis, a small rotation applied in the IMU frame
  double imu_angular_velocity = 0.005;  ///< rad/s, per axis (gyro)
  double imu_linear_acceleration = 0.05;  ///< m/s^2, per axis (accelerometer)
  double joint_position = 0.0005;  ///< rad (encoders)
  double joint_velocity = 0.01;    ///< rad/s (encoders)
};

/// Settings of MujocoSim. Every field has a default; loadSimSettings() overrides any subset.
struct SimSettings {
  /// The scene MJCF used by MujocoSim(const SimSettings&); relative paths are taken relative to
  /// the working directory (loadSimSettings resolves them relative to the YAML file instead).
  std::string scene_path = "urdf/scene.xml";
  /// The MJCF's <option timestep> must equal this (s); the controller runs at this rate and the
  /// delay/push durations are counted in steps of it. Checked at construction (exact to 1e-12).
  double expected_timestep = 0.001;
  /// Sliding friction coefficient of every robot-floor contact. MuJoCo mixes the friction of
  /// the two geoms of a contact (the higher-priority geom's, or the maximum of both), so it is
  /// written into the floor AND into every robot collision geom. Must be > 0.
  double floor_friction = 0.8;
  /// Mass added to the base body in the simulator only (kg, may be negative but must leave a
  /// positive mass). The base CoM is kept and its rotational inertia is scaled by the mass
  /// ratio (a uniformly denser base), so the controller's model is wrong by exactly this.
  double base_mass_add = 0.0;
  /// Adds seeded Gaussian noise (noise.*) to the IMU and joint-encoder readings.
  bool sensor_noise = false;
  SimNoiseSettings noise;  ///< standard deviations, used when sensor_noise is true
  /// Seed of the noise generator; reset() re-seeds, so a reset simulation repeats exactly.
  std::uint64_t noise_seed = 1;
  /// The torque applied during step k is the command given at step k - actuation_delay_steps
  /// (zero before the first command). At the 1 kHz default timestep, steps = milliseconds.
  int actuation_delay_steps = 0;
  /// A foot is "in contact" when the summed normal force of its contacts exceeds this (N).
  double contact_force_threshold = 1.0;
};

/// Reads SimSettings from a YAML map. Every key is optional (absent = the default above):
/// scene_path, expected_timestep, floor_friction, base_mass_add, sensor_noise, noise_seed,
/// actuation_delay_steps, contact_force_threshold, and noise: {imu_orientation,
/// imu_angular_velocity, imu_linear_acceleration, joint_position, joint_velocity}.
/// Unknown keys, wrong types and out-of-range values throw ConfigError naming file and key.
/// A relative scene_path is resolved relative to the directory of node.file().
SimSettings loadSimSettings(const ConfigNode& node);

/// Throws std::invalid_argument naming the field if a value is out of range (negative noise,
/// negative delay, non-finite numbers, ...). MujocoSim's constructor calls it.
void validateSimSettings(const SimSettings& settings);

}  // namespace legged_nmpc
