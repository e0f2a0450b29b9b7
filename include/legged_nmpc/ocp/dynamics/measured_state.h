#pragma once
/// @file measured_state.h
/// The OCP's state s (state_input_layout.h) of a measured or estimated robot state (q, v):
///   s = [h_lin/m, h_ang/m, p_WB, θ_WB, q_j],  h = A(q) v  (centroidal momentum about the CoM).
/// What the MPC starts each update from; the whole-body controller uses the same function for
/// its feedback, so both read the robot through one definition.

#include <Eigen/Core>

#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {

class RobotModel;

/// Writes s of (q, v) into @p s, using @p data as workspace (the centroidal momentum matrix).
/// q = [p_WB, θ_WB ZYX, q_j] (18), v = [v_WB world, ω_WB world, v_j] (18); sizes are the
/// caller's contract (not checked: this is on the 1 kHz path). Allocation-free.
void measuredCentroidalState(const RobotModel& model, RobotData& data, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& v, StateVector* s);

}  // namespace legged_nmpc
