// Compiled once in the core: building the weights runs once per problem (the leg Jacobians need
// the rigid-body model); the per-stage evaluations, a few lines each, stay inline in the header.
#include "legged_nmpc/ocp/cost/tracking_cost.h"

#include "legged_nmpc/model/configuration.h"
#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"

namespace legged_nmpc {

StateVector stateWeightDiagonal(const TrackingWeights& w) {
  StateVector q;
  q.segment<3>(state_index::kComVelocity) = w.com_velocity;
  q.segment<3>(state_index::kAngularMomentum) = w.angular_momentum;
  q.segment<3>(state_index::kBasePosition) = w.base_position;
  q.segment<3>(state_index::kBaseOrientation) = w.base_orientation;
  q.segment<kNumJoints>(state_index::kJointPositions) = w.joint_positions;
  return q;
}

Eigen::Matrix<double, kInputDim, kInputDim> inputWeightMatrix(
    const TrackingWeights& w, const std::array<Eigen::Matrix3d, kNumLegs>& leg_jacobians) {
  Eigen::Matrix<double, kInputDim, kInputDim> R = Eigen::Matrix<double, kInputDim, kInputDim>::Zero();
  for (int i = 0; i < 3 * kNumLegs; ++i) {
    R(input_index::kContactForces + i, input_index::kContactForces + i) =
        w.input_scaling * w.contact_forces(i);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Eigen::Matrix3d W = (w.input_scaling * w.foot_velocities.segment<3>(3 * leg)).asDiagonal();
    const Eigen::Matrix3d& J = leg_jacobians[leg];
    const int o = input_index::jointVelocities(leg);
    R.block<3, 3>(o, o) = J.transpose() * W * J;
  }
  return R;
}

std::array<Eigen::Matrix3d, kNumLegs> nominalLegJacobians(const RobotModel& model,
                                                          const LegFrames& legs) {
  RobotData data(model);
  const Eigen::VectorXd q = neutralConfiguration(model, legs);
  footJacobians(model, data, q);
  std::array<Eigen::Matrix3d, kNumLegs> J;
  for (int leg = 0; leg < kNumLegs; ++leg) J[leg] = legJacobian(data, leg);
  return J;
}

TrackingCost::TrackingCost(const TrackingWeights& weights,
                           const std::array<Eigen::Matrix3d, kNumLegs>& leg_jacobians)
    : q_diag_(stateWeightDiagonal(weights)), R_(inputWeightMatrix(weights, leg_jacobians)) {}

}  // namespace legged_nmpc
