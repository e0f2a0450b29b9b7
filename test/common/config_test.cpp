#include "legged_nmpc/common/config.h"

#include <gtest/gtest.h>

#include <fstream>

#include "legged_nmpc/common/check.h"

namespace legged_nmpc {
namespace {

// Runs @p fn, expects a ConfigError and returns its message.
template <typename Fn>
std::string errorOf(Fn&& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

const char* kText = R"(
cost:
  Q: [1.0, 2.0, 3.0]
  name: trot
  enabled: true
  count: 4
legs:
  - {name: LF, foot: LF_FOOT}
)";

TEST(Config, ReadsValuesOfEveryType) {
  const ConfigNode root = ConfigNode::loadString(kText, "task.yaml");
  const ConfigNode cost = root.child("cost");
  EXPECT_EQ(cost.getVector("Q", 3), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(cost.get<std::string>("name"), "trot");
  EXPECT_TRUE(cost.get<bool>("enabled"));
  EXPECT_EQ(cost.get<int>("count"), 4);
  EXPECT_EQ(cost.getOptional<double>("missing", 7.5), 7.5);
  EXPECT_EQ(root.child("legs").size(), 1u);
  EXPECT_EQ(root.child("legs").at(0).get<std::string>("foot"), "LF_FOOT");
  EXPECT_NO_THROW(cost.expectKeys({"Q", "name", "enabled", "count"}));
}

TEST(Config, MissingKeyNamesFileAndKeyPath) {
  const ConfigNode root = ConfigNode::loadString(kText, "task.yaml");
  EXPECT_EQ(errorOf([&] { root.child("cost").get<double>("R"); }),
            "task.yaml: key 'cost.R': missing (required)");
}

TEST(Config, UnknownKeyIsAnError) {
  const ConfigNode root = ConfigNode::loadString(kText, "task.yaml");
  const std::string msg = errorOf([&] { root.child("cost").expectKeys({"Q", "name"}); });
  EXPECT_NE(msg.find("task.yaml: key 'cost.enabled': unknown key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("known keys here: Q, name"), std::string::npos) << msg;
}

// yaml-cpp keeps both entries of a repeated key and a lookup sees only the first: the second
// "duration" would be ignored without a word.
TEST(Config, RepeatedKeyIsAnError) {
  const ConfigNode root = ConfigNode::loadString("duration: 1.0\nseed: 2\nduration: 2.0\n",
                                                 "scenario.yaml");
  const std::string msg = errorOf([&] { root.expectKeys({"duration", "seed"}); });
  EXPECT_NE(msg.find("scenario.yaml: key 'duration': key given twice"), std::string::npos)
      << msg;
}

TEST(Config, WrongSizeAndTypeAreErrors) {
  const ConfigNode root = ConfigNode::loadString(kText, "task.yaml");
  EXPECT_EQ(errorOf([&] { root.child("cost").getVector("Q", 2); }),
            "task.yaml: key 'cost.Q': expected a sequence of 2 numbers, got a sequence of 3");
  EXPECT_EQ(errorOf([&] { root.child("cost").get<double>("name"); }),
            "task.yaml: key 'cost.name': expected a number, got 'trot'");
  EXPECT_EQ(errorOf([&] { root.child("cost").get<int>("Q"); }),
            "task.yaml: key 'cost.Q': expected an integer, got a sequence of 3");
  EXPECT_EQ(errorOf([&] { root.child("legs").at(0).get<bool>("name"); }),
            "task.yaml: key 'legs[0].name': expected a boolean (true/false), got 'LF'");
}

TEST(Config, NonFiniteNumbersAreRejected) {
  const ConfigNode root = ConfigNode::loadString("gain: .nan\n", "wbc.yaml");
  EXPECT_EQ(errorOf([&] { root.get<double>("gain"); }),
            "wbc.yaml: key 'gain': expected a number, got '.nan'");
}

TEST(Config, MissingAndMalformedFilesNameTheFile) {
  EXPECT_EQ(errorOf([] { ConfigNode::loadFile("/nonexistent/robot.yaml"); }),
            "/nonexistent/robot.yaml: cannot open the file (does it exist?)");
  const std::string path = std::string(LEGGED_NMPC_BINARY_DIR) + "/malformed_config_test.yaml";
  std::ofstream(path) << "a: [1, 2\nb: 3\n";
  const std::string msg = errorOf([&] { ConfigNode::loadFile(path); });
  EXPECT_EQ(msg.rfind(path + ": malformed YAML at line", 0), 0u) << msg;
}

TEST(Check, SizeMessageSaysExpectedAndGot) {
  try {
    checkSize("q", 17, 18, "nq = 6 + number of joints");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "q has size 17, expected 18; hint: nq = 6 + number of joints");
  }
  EXPECT_NO_THROW(checkSize("q", 18, 18));
}

}  // namespace
}  // namespace legged_nmpc
