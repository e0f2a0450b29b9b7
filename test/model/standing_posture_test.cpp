/// balancedStandingPosture: the posture it returns is balanced with the feet where the brief
/// says (same heights and lateral positions, one common x shift), and config/anymal_c/robot.yaml
/// holds exactly that posture, derived from the reference toolbox's default joint state.

#include "legged_nmpc/model/standing_posture.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <urdf_parser/urdf_parser.h>

#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/robot_model.h"

namespace legged_nmpc {
namespace {

const LegFrames& anymalLegs() {
  static const LegFrames legs =
      loadLegFrames(std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/robot.yaml");
  return legs;
}

const RobotModel& anymal() {
  static const RobotModel model = loadRobotModel(anymalLegs().urdf_path, anymalLegs());
  return model;
}

// Centre of the LF foot's collision sphere in its foot frame, from the URDF (the MJCF's foot geoms
// are the same spheres); the same for every leg.
Eigen::Vector3d footSphereCentre() {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(anymalLegs().urdf_path);
  const urdf::LinkConstSharedPtr foot = urdf->getLink("LF_FOOT");
  const urdf::Vector3& p = foot->collision->origin.position;
  return Eigen::Vector3d(p.x, p.y, p.z);
}

BalancedPostureSettings withSpheres() {
  BalancedPostureSettings s;
  s.p_FS = footSphereCentre();
  return s;
}

// Heights of the four contact-sphere centres at @p q_joints.
std::vector<double> sphereHeights(const Eigen::VectorXd& q_joints) {
  RobotData data(anymal());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(anymal().nq());
  q(2) = anymalLegs().nominal_base_height;
  q.tail(12) = q_joints;
  forwardKinematics(anymal(), data, q);
  std::vector<double> z;
  for (int leg = 0; leg < 4; ++leg) {
    z.push_back(contactSphereCentre(anymal(), data, leg, footSphereCentre()).z());
  }
  return z;
}

// The reference toolbox's default joint state (shared/reference/ocs2_defaults.md), LF, RF, LH,
// RH x HAA, HFE, KFE: the starting point of the derivation.
Eigen::VectorXd ocs2DefaultJoints() {
  Eigen::VectorXd q(12);
  q << -0.25, 0.60, -0.85, 0.25, 0.60, -0.85, -0.25, -0.60, 0.85, 0.25, -0.60, 0.85;
  return q;
}

std::string yamlList(const Eigen::VectorXd& q) {
  std::string out = "[";
  char buffer[32];
  for (int i = 0; i < q.size(); ++i) {
    std::snprintf(buffer, sizeof(buffer), "%s%.10f", i == 0 ? "" : ", ", q(i));
    out += buffer;
  }
  return out + "]";
}

TEST(StandingPosture, TheReferenceDefaultPostureIsNotBalanced) {
  // The reason the config does not use it as it is: 9 mm is ±2.4 % of the weight between the
  // front and hind feet under equal forces.
  const StandingBalance b =
      standingBalance(anymal(), ocs2DefaultJoints(), anymalLegs().nominal_base_height);
  EXPECT_LT(b.comOffset().x(), -0.008);
  EXPECT_GT(b.comOffset().x(), -0.010);
}

TEST(StandingPosture, BalancedPostureKeepsFootHeightsAndMovesAllFeetEqually) {
  const double h = anymalLegs().nominal_base_height;
  const Eigen::VectorXd start = ocs2DefaultJoints();
  const StandingBalance before = standingBalance(anymal(), start, h);
  const BalancedPosture balanced = balancedStandingPosture(anymal(), start, h);
  EXPECT_LT(balanced.balance.comOffset().cwiseAbs().maxCoeff(), 1e-9);
  const Eigen::Vector3d shift(balanced.foot_shift, balanced.lateral_foot_shift, 0.0);
  for (int leg = 0; leg < 4; ++leg) {
    const Eigen::Vector3d moved = balanced.balance.p_WF[leg] - before.p_WF[leg];
    EXPECT_LT((moved - shift).cwiseAbs().maxCoeff(), 1e-10) << "leg " << leg;
  }
  // The CoM is behind and (a little) right of the centroid, so the feet move back and right,
  // by a little more than the offset: the legs' mass moves along with them.
  for (int i = 0; i < 2; ++i) {
    const double offset = before.comOffset()(i);
    EXPECT_LT(shift(i) / offset, 1.5) << i;
    EXPECT_GT(shift(i) / offset, 1.0) << i;
  }
  // Left/right mirror symmetry holds up to the lateral correction (HAA flips sign, HFE and KFE
  // are equal).
  const Eigen::VectorXd& q = balanced.joints;
  for (int front_hind : {0, 2}) {
    const int left = 3 * front_hind, right = 3 * (front_hind + 1);
    EXPECT_NEAR(q(left), -q(right), 1e-3);
    EXPECT_NEAR(q(left + 1), q(right + 1), 1e-3);
    EXPECT_NEAR(q(left + 2), q(right + 2), 1e-3);
  }
}

TEST(StandingPosture, AnAlreadyBalancedPostureIsAFixedPoint) {
  const double h = anymalLegs().nominal_base_height;
  const BalancedPosture once = balancedStandingPosture(anymal(), ocs2DefaultJoints(), h);
  const BalancedPosture twice = balancedStandingPosture(anymal(), once.joints, h);
  EXPECT_LT((twice.joints - once.joints).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(std::abs(twice.foot_shift) + std::abs(twice.lateral_foot_shift), 1e-8);
}

TEST(StandingPosture, WithContactSpheresTheSpheresAndTheFeetStayLevel) {
  // A posture with only the foot frames level lifts ANYmal's front spheres 0.2 mm off the floor
  // (the sphere centre sits 22.5 mm up the shank, and front and hind shanks no longer tilt by
  // the same angle), so a simulation started from it rocks. With the spheres the lateral foot
  // positions are free and only the longitudinal offset is removed.
  const double h = anymalLegs().nominal_base_height;
  const Eigen::VectorXd start = ocs2DefaultJoints();
  ASSERT_FALSE(footSphereCentre().isZero());
  const std::vector<double> z_before = sphereHeights(start);
  const BalancedPosture frames_only = balancedStandingPosture(anymal(), start, h);
  const std::vector<double> z_frames = sphereHeights(frames_only.joints);
  EXPECT_GT(std::abs(z_frames[0] - z_frames[2]), 1e-4);
  const BalancedPosture b = balancedStandingPosture(anymal(), start, h, withSpheres());
  const std::vector<double> z = sphereHeights(b.joints);
  const StandingBalance before = standingBalance(anymal(), start, h);
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_NEAR(z[leg], z_before[leg], 1e-10) << "leg " << leg;
    EXPECT_NEAR(b.balance.p_WF[leg].z(), before.p_WF[leg].z(), 1e-10) << "leg " << leg;
    EXPECT_NEAR(b.balance.p_WF[leg].x() - before.p_WF[leg].x(), b.foot_shift, 1e-10);
  }
  EXPECT_LT(std::abs(b.balance.comOffset().x()), 1e-9);
  EXPECT_LT(std::abs(b.balance.comOffset().y()), 1e-3);
  EXPECT_EQ(b.lateral_foot_shift, 0.0);
}

TEST(StandingPosture, TheConfigPostureIsTheBalancedOne) {
  const LegFrames& legs = anymalLegs();
  const BalancedPosture balanced = balancedStandingPosture(
      anymal(), ocs2DefaultJoints(), legs.nominal_base_height, withSpheres());
  const Eigen::VectorXd delta = legs.default_joint_positions - balanced.joints;
  // robot.yaml keeps 10 decimals: enough for every foot to sit at the same height to 1e-10 m.
  EXPECT_LT(delta.cwiseAbs().maxCoeff(), 1e-9)
      << "config/anymal_c/robot.yaml default_joint_positions should be\n  "
      << yamlList(balanced.joints) << "\n(feet moved by " << balanced.foot_shift
      << " m; departure from ocs2_defaults.md "
      << (balanced.joints - ocs2DefaultJoints()).transpose() << " rad; CoM offset "
      << balanced.balance.comOffset().transpose() << " m)";
  const StandingBalance b = standingBalance(anymal(), legs.default_joint_positions,
                                            legs.nominal_base_height);
  EXPECT_LT(std::abs(b.comOffset().x()), 1e-9);
  for (int leg = 1; leg < 4; ++leg) EXPECT_NEAR(b.p_WF[leg].z(), b.p_WF[0].z(), 1e-9);
  const std::vector<double> z = sphereHeights(legs.default_joint_positions);
  for (int leg = 1; leg < 4; ++leg) EXPECT_NEAR(z[leg], z[0], 1e-9);
}

TEST(StandingPosture, RejectsWrongSizes) {
  EXPECT_THROW(standingBalance(anymal(), Eigen::VectorXd::Zero(11), 0.5), std::invalid_argument);
  EXPECT_THROW(balancedStandingPosture(anymal(), Eigen::VectorXd::Zero(13), 0.5),
               std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
