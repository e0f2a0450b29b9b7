#include "legged_nmpc/model/robot_model.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "legged_nmpc/model/centroidal.h"
#include "legged_nmpc/model/crba.h"
#include "legged_nmpc/model/kinematics.h"
#include "model/model_test_utils.h"

namespace legged_nmpc {
namespace {

using testing::anymalLegs;
using testing::anymalModel;
using testing::randomConfiguration;
using testing::sourcePath;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes @p text to a file in the build tree and returns its path.
std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = std::string(LEGGED_NMPC_BINARY_DIR) + "/test_model_" + name;
  std::ofstream(path) << text;
  return path;
}

/// The message of the std::invalid_argument thrown by loadRobotModel(path, legs).
std::string loadError(const std::string& path, const LegFrames& legs) {
  try {
    loadRobotModel(path, legs);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

void expectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

TEST(RobotModel, LoadsAnymalInLegOrder) {
  const RobotModel& model = anymalModel();
  EXPECT_EQ(model.nq(), 18);
  EXPECT_EQ(model.nv(), 18);
  EXPECT_EQ(model.nj(), 12);
  EXPECT_EQ(model.numLegs(), 4);
  EXPECT_EQ(model.numBodies(), 13);
  EXPECT_NEAR(model.totalMass(), 52.13, 0.01);
  EXPECT_EQ(model.jointNames(), anymalLegs().jointNames());
  EXPECT_EQ(model.jointIndex("RH_KFE"), 11);
  EXPECT_EQ(model.legNames(), (std::vector<std::string>{"LF", "RF", "LH", "RH"}));
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_EQ(model.footBody(leg), 3 * leg + 3);
    EXPECT_EQ(model.frameName(model.footFrameId(leg)), anymalLegs().foot_frames[leg]);
    EXPECT_EQ(model.parent(3 * leg + 1), 0);
    EXPECT_EQ(model.parent(3 * leg + 2), 3 * leg + 1);
    EXPECT_EQ(model.parent(3 * leg + 3), 3 * leg + 2);
  }
  // Limits straight from the URDF (LF_HAA: lower -0.72, upper 0.49, 80 N m, 7.5 rad/s).
  EXPECT_DOUBLE_EQ(model.jointPositionLower()(0), -0.72);
  EXPECT_DOUBLE_EQ(model.jointPositionUpper()(0), 0.49);
  EXPECT_DOUBLE_EQ(model.jointEffortLimit()(0), 80.0);
  EXPECT_DOUBLE_EQ(model.jointVelocityLimit()(0), 7.5);
  EXPECT_TRUE(model.hasFrame("base"));
  EXPECT_EQ(model.frameBody(model.frameId("LF_FOOT")), 3);
}

// Joint order follows LegFrames, not the URDF: listing the legs in another order permutes the
// joints, and the dynamics agree after the permutation.
TEST(RobotModel, JointOrderFollowsLegFrames) {
  LegFrames legs = anymalLegs();
  std::swap(legs.leg_names[0], legs.leg_names[3]);
  std::swap(legs.leg_joints[0], legs.leg_joints[3]);
  std::swap(legs.foot_frames[0], legs.foot_frames[3]);
  const RobotModel swapped = loadRobotModel(sourcePath("urdf/anymal_c.urdf"), legs);
  EXPECT_EQ(swapped.jointNames()[0], "RH_HAA");
  const RobotModel& model = anymalModel();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(18, 18);  // v_swapped = P v
  for (int i = 0; i < 6; ++i) P(i, i) = 1;
  for (int j = 0; j < 12; ++j) P(6 + swapped.jointIndex(model.jointNames()[j]), 6 + j) = 1;
  std::mt19937 rng(51);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  RobotData d1(model), d2(swapped);
  const Eigen::MatrixXd M1 = crba(model, d1, q);
  const Eigen::MatrixXd M2 = crba(swapped, d2, Eigen::VectorXd(P * q));
  EXPECT_LT((P.transpose() * M2 * P - M1).norm(), 1e-12);
}

TEST(RobotModel, MissingFileIsNamed) {
  const std::string message = loadError("/nonexistent/robot.urdf", anymalLegs());
  expectContains(message, "/nonexistent/robot.urdf");
  expectContains(message, "cannot open");
}

TEST(RobotModel, MalformedUrdfIsNamed) {
  const std::string path = writeTemp("malformed.urdf", "<robot name='x'><link name='base'>");
  const std::string message = loadError(path, anymalLegs());
  expectContains(message, path);
  expectContains(message, "malformed URDF");
}

TEST(RobotModel, MissingFootFrameIsNamed) {
  LegFrames legs = anymalLegs();
  legs.foot_frames[1] = "RF_TOE";
  const std::string message = loadError(sourcePath("urdf/anymal_c.urdf"), legs);
  expectContains(message, "anymal_c.urdf");
  expectContains(message, "foot frame 'RF_TOE' of leg 'RF' is not a link");
}

TEST(RobotModel, FootOnAnotherLegIsRejected) {
  LegFrames legs = anymalLegs();
  legs.foot_frames[0] = "RF_FOOT";
  expectContains(loadError(sourcePath("urdf/anymal_c.urdf"), legs),
                 "foot frame 'RF_FOOT' of leg 'LF' should move with joint 'LF_KFE', but it moves "
                 "with joint 'RF_KFE'");
}

TEST(RobotModel, LegNamesAndJointListsMustAgree) {
  LegFrames legs = anymalLegs();
  legs.leg_joints.pop_back();
  expectContains(loadError(sourcePath("urdf/anymal_c.urdf"), legs),
                 "LegFrames has 4 leg names but 3 joint lists and 4 foot frames");
  legs = anymalLegs();
  legs.leg_joints[2].pop_back();
  expectContains(loadError(sourcePath("urdf/anymal_c.urdf"), legs),
                 "leg 'LH' has 2 joints, expected 3");
}

TEST(RobotModel, LegJointsMustFormAHipToFootChain) {
  LegFrames legs = anymalLegs();
  std::swap(legs.leg_joints[0][0], legs.leg_joints[0][1]);  // HFE, HAA, KFE
  expectContains(loadError(sourcePath("urdf/anymal_c.urdf"), legs),
                 "leg 'LF': joint 'LF_HFE' should hang from the base 'base' (hip-to-foot "
                 "chain), but it hangs from joint 'LF_HAA'");
  legs = anymalLegs();
  std::swap(legs.leg_joints[0][2], legs.leg_joints[1][2]);  // knees swapped between legs
  expectContains(loadError(sourcePath("urdf/anymal_c.urdf"), legs),
                 "leg 'LF': joint 'RF_KFE' should hang from joint 'LF_HFE'");
}

TEST(RobotModel, UnknownAndMissingJointsAreNamed) {
  LegFrames legs = anymalLegs();
  legs.leg_joints[3][1] = "RH_XYZ";
  expectContains(loadError(sourcePath("urdf/anymal_c.urdf"), legs),
                 "leg 'RH': joint 'RH_XYZ' does not exist");
  // Three legs: the RH joints belong to no leg, which is a mistake in the description.
  legs = anymalLegs();
  legs.leg_names.pop_back();
  legs.leg_joints.pop_back();
  legs.foot_frames.pop_back();
  legs.default_joint_positions.conservativeResize(9);
  expectContains(loadError(sourcePath("urdf/anymal_c.urdf"), legs),
                 "movable joint 'RH_HAA' belongs to no leg");
}

TEST(RobotModel, BaseLinkMustExistAndBeTheRoot) {
  LegFrames legs = anymalLegs();
  legs.base_link = "torso";
  expectContains(loadError(sourcePath("urdf/anymal_c.urdf"), legs),
                 "base link 'torso' does not exist");
  legs.base_link = "LF_HIP";
  expectContains(loadError(sourcePath("urdf/anymal_c.urdf"), legs),
                 "base link 'LF_HIP' is not the root of the tree (joint 'LF_HAA' attaches it to "
                 "'base')");
}

TEST(RobotModel, PrismaticJointsAreRejected) {
  std::string urdf = readFile(sourcePath("urdf/anymal_c.urdf"));
  const std::string from = "<joint name=\"LF_KFE\" type=\"revolute\">";
  const auto pos = urdf.find(from);
  ASSERT_NE(pos, std::string::npos);
  urdf.replace(pos, from.size(), "<joint name=\"LF_KFE\" type=\"prismatic\">");
  const std::string path = writeTemp("prismatic.urdf", urdf);
  expectContains(loadError(path, anymalLegs()), "joint 'LF_KFE' is neither fixed nor revolute");
}

// The reference URDF (about 78 links, dozens of fixed joints) and our lumped 13-link URDF
// describe the same robot: merging the fixed joints must reproduce the same mass, CoM, feet,
// Jacobians and mass matrix.
TEST(RobotModel, FixedJointMergingMatchesTheLumpedUrdf) {
  const std::string reference =
      std::string(LEGGED_NMPC_SOURCE_DIR) + "/../shared/reference/anymal_c/anymal_c_full.urdf";
  if (!std::filesystem::exists(reference)) GTEST_SKIP() << reference << " is not available";
  const RobotModel full = loadRobotModel(reference, anymalLegs());
  const RobotModel& lumped = anymalModel();
  EXPECT_GT(full.numFrames(), 70);
  EXPECT_EQ(full.numBodies(), lumped.numBodies());
  EXPECT_NEAR(full.totalMass(), lumped.totalMass(), 1e-9);
  EXPECT_NEAR(full.totalMass(), 52.13, 0.01);
  RobotData d_full(full), d_lumped(lumped);
  std::mt19937 rng(52);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(lumped, rng);
    EXPECT_LT((centerOfMass(full, d_full, q) - centerOfMass(lumped, d_lumped, q)).norm(), 1e-9);
    footJacobians(full, d_full, q);
    footJacobians(lumped, d_lumped, q);
    for (int leg = 0; leg < 4; ++leg) {
      EXPECT_LT((d_full.p_WF[leg] - d_lumped.p_WF[leg]).norm(), 1e-9);
      EXPECT_LT((d_full.J_WF[leg] - d_lumped.J_WF[leg]).norm(), 1e-9);
    }
    EXPECT_LT((crba(full, d_full, q) - crba(lumped, d_lumped, q)).norm(), 1e-9) << trial;
  }
}

}  // namespace
}  // namespace legged_nmpc
