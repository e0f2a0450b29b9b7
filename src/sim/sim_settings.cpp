#include "legged_nmpc/sim/sim_settings.h"
#include "legged_nmpc/common/config.h"

#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace legged_nmpc {
namespace {

// Upper bound of the actuation delay: a longer one is certainly a unit mistake (ms vs s), and
// the ring buffer is preallocated with one entry per step.
constexpr int kMaxActuationDelaySteps = 1000;
// Upper bound of the IMU rate divider: 1 Hz at the 1 kHz step; slower is not an IMU.
constexpr int kMaxImuRateDivider = 1000;

void require(bool ok, const std::string& field, const std::string& expectation, double value) {
  if (ok) return;
  std::ostringstream msg;
  msg << "SimSettings." << field << ": expected " << expectation << ", got " << value;
  throw std::invalid_argument(msg.str());
}

}  // namespace

void validateSimSettings(const SimSettings& s) {
  require(std::isfinite(s.expected_timestep) && s.expected_timestep > 0.0, "expected_timestep",
          "a positive time step (s)", s.expected_timestep);
  require(std::isfinite(s.floor_friction) && s.floor_friction > 0.0, "floor_friction",
          "a positive friction coefficient", s.floor_friction);
  require(std::isfinite(s.base_mass_add), "base_mass_add", "a finite mass (kg)", s.base_mass_add);
  require(s.actuation_delay_steps >= 0 && s.actuation_delay_steps <= kMaxActuationDelaySteps,
          "actuation_delay_steps", "0 ... 1000 steps", s.actuation_delay_steps);
  require(std::isfinite(s.contact_force_threshold) && s.contact_force_threshold >= 0.0,
          "contact_force_threshold", "a non-negative force (N)", s.contact_force_threshold);
  const SimNoiseSettings& n = s.noise;
  const std::pair<const char*, double> noise[] = {
      {"noise.gyro.noise_density", n.gyro.noise_density},
      {"noise.gyro.bias_random_walk", n.gyro.bias_random_walk},
      {"noise.gyro.initial_bias_std", n.gyro.initial_bias_std},
      {"noise.accelerometer.noise_density", n.accelerometer.noise_density},
      {"noise.accelerometer.bias_random_walk", n.accelerometer.bias_random_walk},
      {"noise.accelerometer.initial_bias_std", n.accelerometer.initial_bias_std},
      {"noise.joint_position_resolution", n.joint_position_resolution},
      {"noise.joint_position_noise", n.joint_position_noise},
      {"noise.joint_velocity_noise", n.joint_velocity_noise},
      {"noise.joint_torque_noise", n.joint_torque_noise},
      {"noise.scale", n.scale}};
  for (const auto& [name, value] : noise) {
    require(std::isfinite(value) && value >= 0.0, name, "a finite value >= 0", value);
  }
  require(n.imu_rate_divider >= 1 && n.imu_rate_divider <= kMaxImuRateDivider,
          "noise.imu_rate_divider", "1 ... 1000 steps", n.imu_rate_divider);
}

namespace {

// A finite number >= 0 at @p key of @p node: required, or optional (absent = *value kept).
void readNonNegative(const ConfigNode& node, const std::string& key, bool required,
                     double* value) {
  if (!required && !node.has(key)) return;
  const double v = node.get<double>(key);  // non-finite numbers are rejected there
  if (!(v >= 0.0)) {
    throw ConfigError(node.where(key) + ": expected a value >= 0, got " + std::to_string(v));
  }
  *value = v;
}

// The map @p key of @p node, with exactly the keys @p allowed; nullopt if optional and absent.
std::optional<ConfigNode> readMap(const ConfigNode& node, const std::string& key, bool required,
                                  const std::vector<std::string>& allowed) {
  if (!required && !node.has(key)) return std::nullopt;
  const ConfigNode child = node.child(key);
  if (!child.isMap()) throw ConfigError(child.where() + ": expected a map");
  child.expectKeys(allowed);
  return child;
}

void readTriad(const ConfigNode& imu, const std::string& key, bool required,
               SimImuTriadNoise* triad) {
  const auto node =
      readMap(imu, key, required, {"noise_density", "bias_random_walk", "initial_bias_std"});
  if (!node) return;
  readNonNegative(*node, "noise_density", required, &triad->noise_density);
  readNonNegative(*node, "bias_random_walk", required, &triad->bias_random_walk);
  readNonNegative(*node, "initial_bias_std", required, &triad->initial_bias_std);
}

// The keys of a sensor model (loadSensorModel's map) below @p node, which has been checked
// for unknown keys already. @p required: every key must be there (a sensor-model file); else
// each one overrides the value in @p n.
void readSensorModel(const ConfigNode& node, bool required, SimNoiseSettings* n) {
  if (const auto imu = readMap(node, "imu", required, {"rate_divider", "gyro", "accelerometer"})) {
    if (required || imu->has("rate_divider")) {
      const int divider = imu->get<int>("rate_divider");
      if (divider < 1 || divider > kMaxImuRateDivider) {
        throw ConfigError(imu->where("rate_divider") + ": expected 1 ... 1000 steps, got " +
                          std::to_string(divider));
      }
      n->imu_rate_divider = divider;
    }
    readTriad(*imu, "gyro", required, &n->gyro);
    readTriad(*imu, "accelerometer", required, &n->accelerometer);
  }
  if (const auto enc = readMap(node, "joint_encoders", required,
                               {"position_resolution", "position_noise", "velocity_noise"})) {
    readNonNegative(*enc, "position_resolution", required, &n->joint_position_resolution);
    readNonNegative(*enc, "position_noise", required, &n->joint_position_noise);
    readNonNegative(*enc, "velocity_noise", required, &n->joint_velocity_noise);
  }
  if (const auto tau = readMap(node, "joint_torques", required, {"noise"})) {
    readNonNegative(*tau, "noise", required, &n->joint_torque_noise);
  }
}

}  // namespace

SimNoiseSettings loadSensorModel(const ConfigNode& node) {
  if (!node.isMap()) throw ConfigError(node.where() + ": expected a map of the sensor model");
  node.expectKeys({"imu", "joint_encoders", "joint_torques"});
  SimNoiseSettings n;
  readSensorModel(node, /*required=*/true, &n);
  return n;
}

SimNoiseSettings loadSensorModel(const std::string& sensors_yaml) {
  return loadSensorModel(ConfigNode::loadFile(sensors_yaml));
}

SimSettings loadSimSettings(const ConfigNode& node) {
  if (!node.isMap()) throw ConfigError(node.where() + ": expected a map of simulator settings");
  node.expectKeys({"scene_path", "expected_timestep", "floor_friction", "base_mass_add",
                   "sensor_noise", "noise", "noise_seed", "actuation_delay_steps",
                   "contact_force_threshold"});
  SimSettings s;
  if (node.has("scene_path")) {
    const std::filesystem::path scene(node.get<std::string>("scene_path"));
    s.scene_path = scene.is_absolute()
                       ? scene.string()
                       : (std::filesystem::path(node.file()).parent_path() / scene)
                             .lexically_normal()
                             .string();
  }
  s.expected_timestep = node.getOptional<double>("expected_timestep", s.expected_timestep);
  s.floor_friction = node.getOptional<double>("floor_friction", s.floor_friction);
  s.base_mass_add = node.getOptional<double>("base_mass_add", s.base_mass_add);
  s.sensor_noise = node.getOptional<bool>("sensor_noise", s.sensor_noise);
  if (node.has("noise_seed")) {
    const int seed = node.get<int>("noise_seed");
    if (seed < 0) {
      throw ConfigError(node.where("noise_seed") + ": expected a non-negative integer, got " +
                        std::to_string(seed));
    }
    s.noise_seed = static_cast<std::uint64_t>(seed);
  }
  s.actuation_delay_steps =
      node.getOptional<int>("actuation_delay_steps", s.actuation_delay_steps);
  s.contact_force_threshold =
      node.getOptional<double>("contact_force_threshold", s.contact_force_threshold);
  if (const auto noise = node.optionalChild("noise")) {
    if (!noise->isMap()) throw ConfigError(noise->where() + ": expected a map (the sensor model)");
    noise->expectKeys({"imu", "joint_encoders", "joint_torques", "scale"});
    readSensorModel(*noise, /*required=*/false, &s.noise);
    readNonNegative(*noise, "scale", /*required=*/false, &s.noise.scale);
  }
  // Range errors name the file and key too.
  try {
    validateSimSettings(s);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(node.where() + ": " + e.what());
  }
  return s;
}

}  // namespace legged_nmpc
