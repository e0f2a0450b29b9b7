#pragma once
/// @file plan_geometry.h
/// The MPC's plan as points to draw (the live viewer, include/legged_nmpc/sim/viewer.h): the
/// planned foot paths, the planned base path, the contact forces of the first interval and the
/// support polygon of its stance feet, all in the world frame (m, N).
///
/// The plan's foot positions are not stored in the policy: they follow from each node's state
/// s_k = [v_com, L/m, p_WB, θ_WB ZYX, q_j] (ocp/dynamics/state_input_layout.h) through the model's
/// forward kinematics with the configuration q_k = [p_WB, θ_WB, q_j] = s_k[6..23].

#include <Eigen/Core>
#include <array>
#include <vector>

#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/mpc/policy.h"

namespace legged_nmpc {

/// One policy's plan, world frame. Leg order LF, RF, LH, RH.
struct PlanGeometry {
  bool valid = false;  ///< false: the policy was not valid (nothing to draw)
  /// Per leg: planned foot position p_WF at the nodes t_0..t_N (N + 1 points each).
  std::array<std::vector<Eigen::Vector3d>, 4> foot_paths;
  /// Planned base position p_WB at the nodes t_0..t_N.
  std::vector<Eigen::Vector3d> base_path;
  /// Per leg: the planned contact force u_0's f_leg (N, world, ground on the robot) and
  /// whether the leg is in contact in interval 0 (a swing leg's force is zero).
  std::array<Eigen::Vector3d, 4> forces{};
  std::array<bool, 4> in_contact{};
  /// The support polygon of interval 0: the stance feet's planned positions at t_0 in the
  /// order LF, RF, RH, LH (around the body, so consecutive points are edges), 0..4 points.
  std::vector<Eigen::Vector3d> support_polygon;
};

/// Fills @p out from @p policy. @p data is a workspace of @p model. Allocates only while the
/// vectors of @p out grow to the horizon (reuse one PlanGeometry: no allocation after that).
void computePlanGeometry(const RobotModel& model, const Policy& policy, RobotData* data,
                         PlanGeometry* out);

}  // namespace legged_nmpc
