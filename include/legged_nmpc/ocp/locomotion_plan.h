#pragma once
/// @file locomotion_plan.h
/// What a user does with a solved LocomotionProblem: summarize the plan (forces, foot speeds in
/// stance, friction margins, swing apexes), shift it as the warm start of the next horizon
/// (paper §4.1: the last state is replicated and the inputs of the new part of the horizon come
/// from the references), write it as CSV, and the initial-guess study of the paper (§4.2,
/// Table 2 and Fig. 9). Used by legged_nmpc_plan and the acceptance tests; none of this is on the
/// real-time path (it allocates).

#include <Eigen/Core>
#include <array>
#include <iosfwd>
#include <limits>
#include <vector>

#include "legged_nmpc/ocp/dynamics/centroidal_dynamics.h"
#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/locomotion_problem.h"
#include "legged_nmpc/solver/sqp_result.h"

namespace legged_nmpc {

/// Physical summary of a plan (SqpResult of a LocomotionProblem).
struct PlanSummary {
  /// Mean contact force of each foot over the intervals in which it is in contact (N, world);
  /// zero for a foot that never is.
  std::array<Eigen::Vector3d, kNumLegs> mean_stance_force{};
  double min_normal_force = std::numeric_limits<double>::infinity();   ///< over stance feet (N)
  double max_normal_force = -std::numeric_limits<double>::infinity();  ///< over stance feet (N)
  double max_tangential_force = 0.0;  ///< max ‖(f_x, f_y)‖ of stance feet (N)
  double max_swing_force = 0.0;       ///< max |f_i| component of swing feet (N), should be 0
  double max_stance_foot_speed = 0.0; ///< max ‖v_WF‖ of stance feet at the nodes (m/s)
  double max_joint_velocity = 0.0;    ///< max |v_j| over all inputs (rad/s)
  /// min over stance feet and intervals of μ_c f_z − sqrt(f_x² + f_y² + ε) (N); ≥ 0 inside the
  /// cone.
  double min_friction_margin = std::numeric_limits<double>::infinity();
  Eigen::Vector3d final_com_velocity = Eigen::Vector3d::Zero();  ///< v_com at node N (m/s)
  Eigen::Vector3d final_base_position = Eigen::Vector3d::Zero(); ///< p_WB at node N (m)
  /// Swings whose lift-off and touchdown are both inside the horizon, and the largest
  /// |max_k z_foot(t_k) − apex height| over them (m).
  int num_apexes = 0;
  double max_apex_error = 0.0;
};

/// Evaluates @p plan (x_0..x_N, u_0..u_{N−1}) against the contact flags, swing references and
/// friction cone of @p problem (as set up for that solve).
PlanSummary summarizePlan(const LocomotionProblem& problem, const SqpResult& plan);

/// Index of the interval of @p times (N+1 increasing node times) that contains @p t, clamped to
/// 0..N−1.
int intervalIndex(const std::vector<double>& times, double t);

/// The warm start of @p problem (already set up for the new horizon) from the previous plan
/// @p previous (paper §4.1), for a gait schedule that did not change in the overlap:
///  * inside the old horizon: states interpolated linearly at the new node times, x_0 = the
///    problem's initial state; inputs of the old interval containing the midpoint of each new
///    interval (zero-order hold, as in the OCP);
///  * beyond it (the new part of the horizon): the input of the latest old interval with the
///    same contact flags (for a periodic gait the legs keep doing what they did in that mode;
///    the paper's plain input reference would leave stance feet sliding with the base), or the
///    input reference if there is none, and states rolled out with the dynamics (RK4) so that
///    the new part starts without dynamics defects.
void shiftGuess(const LocomotionProblem& problem, const SqpResult& previous,
                std::vector<Eigen::VectorXd>* x, std::vector<Eigen::VectorXd>* u);

/// Writes @p plan as CSV: one row per node, columns t, s0..s23, u0..u23, c_LF, c_RF, c_LH, c_RH
/// (1 = in contact). Node N repeats the last input and contact flags (zero-order hold).
void writePlanCsv(const LocomotionProblem& problem, const SqpResult& plan, std::ostream& out);

}  // namespace legged_nmpc
