#include "legged_nmpc/sim/sim_settings.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace legged_nmpc {
namespace {

// Upper bound of the actuation delay: a longer one is certainly a unit mistake (ms vs s), and
// the ring buffer is preallocated with one entry per step.
constexpr int kMaxActuationDelaySteps = 1000;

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
  const std::pair<const char*, double> noise[] = {
      {"noise.imu_orientation", s.noise.imu_orientation},
      {"noise.imu_angular_velocity", s.noise.imu_angular_velocity},
      {"noise.imu_linear_acceleration", s.noise.imu_linear_acceleration},
      {"noise.joint_position", s.noise.joint_position},
      {"noise.joint_velocity", s.noise.joint_velocity}};
  for (const auto& [name, value] : noise) {
    require(std::isfinite(value) && value >= 0.0, name, "a non-negative standard deviation",
            value);
  }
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
    if (!noise->isMap()) throw ConfigError(noise->where() + ": expected a map of std-devs");
    noise->expectKeys({"imu_orientation", "imu_angular_velocity", "imu_linear_acceleration",
                       "joint_position", "joint_velocity"});
    SimNoiseSettings& n = s.noise;
    n.imu_orientation = noise->getOptional<double>("imu_orientation", n.imu_orientation);
    n.imu_angular_velocity =
        noise->getOptional<double>("imu_angular_velocity", n.imu_angular_velocity);
    n.imu_linear_acceleration =
        noise->getOptional<double>("imu_linear_acceleration", n.imu_linear_acceleration);
    n.joint_position = noise->getOptional<double>("joint_position", n.joint_position);
    n.joint_velocity = noise->getOptional<double>("joint_velocity", n.joint_velocity);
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
