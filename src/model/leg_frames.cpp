#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/common/config.h"

#include <filesystem>
#include <set>

namespace legged_nmpc {

std::vector<std::string> LegFrames::jointNames() const {
  std::vector<std::string> names;
  for (const auto& leg : leg_joints) names.insert(names.end(), leg.begin(), leg.end());
  return names;
}

LegFrames loadLegFrames(const std::string& robot_yaml_path) {
  return loadLegFrames(ConfigNode::loadFile(robot_yaml_path));
}

LegFrames loadLegFrames(const ConfigNode& root) {
  root.expectKeys({"urdf", "base_link", "legs", "default_joint_positions", "nominal_base_height"});
  LegFrames legs;
  const std::string urdf = root.get<std::string>("urdf");
  const std::filesystem::path urdf_path(urdf);
  const std::filesystem::path yaml_dir = std::filesystem::path(root.file()).parent_path();
  legs.urdf_path =
      urdf_path.is_absolute() ? urdf : (yaml_dir / urdf_path).lexically_normal().string();
  legs.base_link = root.get<std::string>("base_link");

  const ConfigNode leg_list = root.child("legs");
  if (!leg_list.isSequence() || leg_list.size() == 0) {
    throw ConfigError(root.where("legs") + ": expected a non-empty sequence of legs");
  }
  std::set<std::string> seen;
  for (std::size_t i = 0; i < leg_list.size(); ++i) {
    const ConfigNode leg = leg_list.at(i);
    if (!leg.isMap()) throw ConfigError(leg.where() + ": expected a map {name, joints, foot}");
    leg.expectKeys({"name", "joints", "foot"});
    const std::string name = leg.get<std::string>("name");
    if (!seen.insert(name).second) {
      throw ConfigError(leg.where("name") + ": leg name '" + name + "' appears twice");
    }
    legs.leg_names.push_back(name);
    legs.leg_joints.push_back(leg.getStrings("joints", kJointsPerLeg));
    legs.foot_frames.push_back(leg.get<std::string>("foot"));
  }
  std::set<std::string> joints;
  for (const std::string& j : legs.jointNames()) {
    if (!joints.insert(j).second) {
      throw ConfigError(root.where("legs") + ": joint '" + j + "' belongs to more than one leg");
    }
  }
  legs.default_joint_positions = root.getVector("default_joint_positions", legs.numJoints());
  legs.nominal_base_height = root.get<double>("nominal_base_height");
  if (!(legs.nominal_base_height > 0.0)) {
    throw ConfigError(root.where("nominal_base_height") + ": expected a positive height, got " +
                      std::to_string(legs.nominal_base_height));
  }
  return legs;
}

}  // namespace legged_nmpc
