#pragma once
/// @file leg_frames.h
/// The names that tie a robot's URDF to the controller's conventions (README.md "Conventions"): the base
/// link, the legs in the order used everywhere (LF, RF, LH, RH for ANYmal), each leg's joints
/// from hip to foot, the foot frames, and the standing posture. Read from
/// config/<robot>/robot.yaml.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace legged_nmpc {

class ConfigNode;  // common/config.h (yaml-cpp): only loadLegFrames(const ConfigNode&) needs it

/// Joints per leg: every leg is a HAA-HFE-KFE chain (the 3x3 leg Jacobians rely on it).
inline constexpr int kJointsPerLeg = 3;

/// The robot's naming and standing posture (from robot.yaml).
struct LegFrames {
  std::string base_link;                             ///< URDF link of the floating base
  std::vector<std::string> leg_names;                ///< leg order everywhere, e.g. LF RF LH RH
  std::vector<std::vector<std::string>> leg_joints;  ///< per leg, hip to foot (HAA, HFE, KFE)
  std::vector<std::string> foot_frames;              ///< per leg, URDF link of the contact point
  Eigen::VectorXd default_joint_positions;           ///< nj = 3 * legs, leg order (rad)
  double nominal_base_height = 0.0;                  ///< base origin above the ground (m)
  std::string urdf_path;  ///< the URDF, resolved relative to the yaml file's directory

  int numLegs() const { return static_cast<int>(leg_names.size()); }
  int numJoints() const { return kJointsPerLeg * numLegs(); }
  /// All joint names in leg order (nj).
  std::vector<std::string> jointNames() const;
};

/// Reads robot.yaml strictly (keys: urdf, base_link, legs[{name, joints, foot}],
/// default_joint_positions, nominal_base_height). Every error is a ConfigError
/// (std::invalid_argument) naming the file and the key.
LegFrames loadLegFrames(const std::string& robot_yaml_path);

/// The same from an already parsed node; `urdf` is resolved relative to the directory of
/// root.file().
LegFrames loadLegFrames(const ConfigNode& root);

}  // namespace legged_nmpc
