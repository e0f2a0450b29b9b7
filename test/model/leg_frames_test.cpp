#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/common/config.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace legged_nmpc {
namespace {

const char* kValid = R"(
urdf: ../../urdf/anymal_c.urdf
base_link: base
legs:
  - {name: LF, joints: [LF_HAA, LF_HFE, LF_KFE], foot: LF_FOOT}
  - {name: RF, joints: [RF_HAA, RF_HFE, RF_KFE], foot: RF_FOOT}
default_joint_positions: [-0.25, 0.6, -0.85, 0.25, 0.6, -0.85]
nominal_base_height: 0.5
)";

std::string errorOf(const std::string& text) {
  try {
    loadLegFrames(ConfigNode::loadString(text, "dir/robot.yaml"));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  if (pos == std::string::npos) throw std::logic_error("test text has no " + from);
  return text.replace(pos, from.size(), to);
}

void expectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

TEST(LegFrames, LoadsTheAnymalConfig) {
  const std::string path = std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/robot.yaml";
  const LegFrames legs = loadLegFrames(path);
  EXPECT_EQ(legs.base_link, "base");
  EXPECT_EQ(legs.leg_names, (std::vector<std::string>{"LF", "RF", "LH", "RH"}));
  EXPECT_EQ(legs.leg_joints[2], (std::vector<std::string>{"LH_HAA", "LH_HFE", "LH_KFE"}));
  EXPECT_EQ(legs.foot_frames[3], "RH_FOOT");
  EXPECT_EQ(legs.numJoints(), 12);
  EXPECT_EQ(legs.jointNames()[4], "RF_HFE");
  EXPECT_EQ(legs.default_joint_positions.size(), 12);
  EXPECT_DOUBLE_EQ(legs.default_joint_positions(8), 0.8419441008);
  EXPECT_DOUBLE_EQ(legs.nominal_base_height, 0.575);
  // `urdf:` is relative to the yaml file.
  EXPECT_TRUE(std::filesystem::equivalent(
      legs.urdf_path, std::string(LEGGED_NMPC_SOURCE_DIR) + "/urdf/anymal_c.urdf"));
}

TEST(LegFrames, ResolvesTheUrdfRelativeToTheYaml) {
  const LegFrames legs = loadLegFrames(ConfigNode::loadString(kValid, "/a/b/c/robot.yaml"));
  EXPECT_EQ(legs.urdf_path, "/a/urdf/anymal_c.urdf");
  EXPECT_EQ(legs.numLegs(), 2);
}

TEST(LegFrames, ErrorsNameTheFileAndTheKey) {
  expectContains(errorOf(replaced(kValid, "base_link: base\n", "")), "dir/robot.yaml");
  expectContains(errorOf(replaced(kValid, "base_link: base\n", "")), "base_link");
  expectContains(errorOf(std::string(kValid) + "extra: 1\n"), "extra");
  expectContains(errorOf(replaced(kValid, "[LF_HAA, LF_HFE, LF_KFE]", "[LF_HAA, LF_HFE]")),
                 "expected a sequence of 3 strings, got a sequence of 2");
  expectContains(errorOf(replaced(kValid, "-0.25, 0.6, -0.85, 0.25, 0.6, -0.85", "1, 2, 3")),
                 "default_joint_positions");
  expectContains(errorOf(replaced(kValid, "name: RF", "name: LF")),
                 "leg name 'LF' appears twice");
  expectContains(errorOf(replaced(kValid, "RF_HAA, RF_HFE", "LF_HAA, RF_HFE")),
                 "joint 'LF_HAA' belongs to more than one leg");
  expectContains(errorOf(replaced(kValid, "nominal_base_height: 0.5", "nominal_base_height: -1")),
                 "nominal_base_height");
  expectContains(errorOf(replaced(kValid, "foot: RF_FOOT}", "foot: RF_FOOT, toe: 1}")), "toe");
}

TEST(LegFrames, MissingFileIsNamed) {
  try {
    loadLegFrames("/nonexistent/robot.yaml");
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    expectContains(e.what(), "/nonexistent/robot.yaml");
  }
}

}  // namespace
}  // namespace legged_nmpc
