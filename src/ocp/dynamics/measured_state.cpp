/// @file measured_state.cpp
// Compiled once in the core: one call per control step, nothing gains from inlining it.

#include "legged_nmpc/ocp/dynamics/measured_state.h"

#include "legged_nmpc/model/centroidal.h"
#include "legged_nmpc/model/robot_model.h"

namespace legged_nmpc {

void measuredCentroidalState(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& v, StateVector* s) {
  const Vector6Tpl<double>& h = centroidalMomentum(model, data, q, v);
  const double m = model.totalMass();
  s->segment<3>(state_index::kComVelocity) = h.head<3>() / m;
  s->segment<3>(state_index::kAngularMomentum) = h.tail<3>() / m;
  s->segment<3>(state_index::kBasePosition) = q.head<3>();
  s->segment<3>(state_index::kBaseOrientation) = q.segment<3>(3);
  s->segment<kNumJoints>(state_index::kJointPositions) = q.tail<kNumJoints>();
}

}  // namespace legged_nmpc
