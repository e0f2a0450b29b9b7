#pragma once
/// @file centroidal_test_robot.h
/// Shared fixture pieces for the ocp/ centroidal tests: the ANYmal C model and seeded random
/// states and inputs in the ranges the brief asks for (random base pose, joints within their
/// limits, contact forces of ~100 N, joint velocities of ~1 rad/s).

#include <Eigen/Core>
#include <algorithm>
#include <random>
#include <string>

#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc::testing {

/// The robot every centroidal test uses (config/anymal_c/robot.yaml + its URDF).
struct AnymalC {
  LegFrames legs = loadLegFrames(std::string(LEGGED_NMPC_SOURCE_DIR) +
                                 "/config/anymal_c/robot.yaml");
  RobotModel model = loadRobotModel(legs);
};

/// Joint positions uniform within the URDF limits (continuous joints: ±π) (12).
inline Eigen::Matrix<double, kNumJoints, 1> randomJointPositions(const RobotModel& model,
                                                                 std::mt19937& rng) {
  Eigen::Matrix<double, kNumJoints, 1> q;
  for (int j = 0; j < kNumJoints; ++j) {
    const double lo = std::max(model.jointPositionLower()(j), -M_PI);
    const double hi = std::min(model.jointPositionUpper()(j), M_PI);
    q(j) = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

/// A random state: momentum of a trotting robot, base anywhere near the origin with yaw in
/// [−π, π] and pitch/roll within ±0.6 rad, joints within their limits.
inline StateVector randomState(const RobotModel& model, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), tilt(-0.6, 0.6), xy(-1.0, 1.0),
      z(0.3, 0.7);
  StateVector s;
  for (int i = 0; i < 3; ++i) s(state_index::kComVelocity + i) = 0.5 * n(rng);
  for (int i = 0; i < 3; ++i) s(state_index::kAngularMomentum + i) = 0.05 * n(rng);
  s.segment<3>(state_index::kBasePosition) << xy(rng), xy(rng), z(rng);
  s.segment<3>(state_index::kBaseOrientation) << yaw(rng), tilt(rng), tilt(rng);
  s.segment<kNumJoints>(state_index::kJointPositions) = randomJointPositions(model, rng);
  return s;
}

/// A random input: contact forces with x, y in ±100 N and z in [0, 200] N, joint velocities
/// ~ N(0, 1) rad/s.
inline InputVector randomInput(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> fxy(-100.0, 100.0), fz(0.0, 200.0);
  InputVector u;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    u.segment<3>(input_index::contactForce(leg)) << fxy(rng), fxy(rng), fz(rng);
  }
  for (int j = 0; j < kNumJoints; ++j) u(input_index::kJointVelocities + j) = n(rng);
  return u;
}

}  // namespace legged_nmpc::testing
