#pragma once
/// @file standing_posture.h
/// A statically balanced standing posture: the joint angles for which the centre of mass lies
/// above the centroid of the feet, so that four equal normal forces m·g/4 — the input reference
/// of the stance OCP (paper §4.2) — hold the robot with zero net torque about the CoM.
///
/// Why it is needed: at the reference toolbox's default joint state (docs/method_notes.md, reference defaults) ANYmal C's
/// CoM is 9.0 mm behind the centroid of its feet (the base link's own CoM sits 18 mm behind the
/// base origin), so the equal-force stance is not an equilibrium: the planner has to shift
/// ±2.4 % of the weight between front and hind feet and move the joints to keep balance.
///
/// How it is obtained (balancedStandingPosture): the base stays level at the given height, every
/// foot keeps the height it has at the starting posture, and all four feet move by the same
/// horizontal offset d in the base frame. Each leg's three joints follow by Newton's method on
/// its 3×3 Jacobian (exact inverse kinematics; the knee stays on the branch of the starting
/// posture), and d is the root of g(d) = (CoM − feet centroid) at q(d), by Newton's method with
/// a finite-difference Jacobian (the legs carry mass, so the CoM moves with them).
///
/// Two variants, by what the third degree of freedom of each leg holds:
///  * foot frames only (p_FS = 0): the feet keep their lateral positions too and d = (d_x, d_y)
///    also removes the lateral CoM offset (0.09 mm for ANYmal C);
///  * with contact spheres (p_FS ≠ 0, what robot.yaml uses): the sphere centres keep their
///    heights as well, the feet's lateral positions are free and d = d_x. Why: the sphere sits
///    22.5 mm up the shank from the foot frame, so once front and hind shanks no longer tilt by
///    mirrored angles, level foot frames leave the front spheres 0.2 mm above the floor, and a
///    simulation started there rocks (slow surge-pitch oscillation, 1 mm/s still after 2 s under
///    joint PD). Keeping both heights costs a small HAA change (front feet out, hind feet in)
///    and leaves the lateral offset; the posture stays left/right mirror-symmetric.
/// The lateral 0.09 mm is what remains in the stance plan: ±0.1 % of the load between left and
/// right feet and joint velocities below 1e-3 rad/s.
/// This is a set-up computation (it allocates); the result is written to the robot's config
/// (config/anymal_c/robot.yaml) and a test checks that the config equals it.

#include <Eigen/Core>
#include <vector>

#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/model/spatial.h"

namespace legged_nmpc {

/// The CoM and the feet of a standing robot: base at (0, 0, base_height), level.
struct StandingBalance {
  Eigen::Vector3d p_WCoM = Eigen::Vector3d::Zero();           ///< centre of mass (3, m)
  Eigen::Vector3d p_WFeetCentroid = Eigen::Vector3d::Zero();  ///< mean of the feet (3, m)
  std::vector<Eigen::Vector3d> p_WF;                          ///< each foot (numLegs x 3, m)
  /// Horizontal offset of the CoM from the centroid of the feet, p_WCoM − p_WFeetCentroid in x
  /// and y (2, m).
  Eigen::Vector2d comOffset() const { return (p_WCoM - p_WFeetCentroid).head<2>(); }
};

/// CoM and feet of @p model with the base at (0, 0, @p base_height), level, and the joints at
/// @p q_joints (nj). Throws std::invalid_argument for a wrong size.
StandingBalance standingBalance(const RobotModel& model,
                                const Eigen::Ref<const Eigen::VectorXd>& q_joints,
                                double base_height);

/// Settings of balancedStandingPosture.
struct BalancedPostureSettings {
  double com_tolerance = 1e-9;  ///< stop when the CoM offset removed is below this (m)
  double ik_tolerance = 1e-12;  ///< inverse kinematics: foot position error (m)
  int max_iterations = 50;      ///< per loop (Newton on d, Newton per leg)
  /// Centre of each foot's contact sphere in its foot frame (3, m), e.g. (0, 0, 0.0225) for
  /// ANYmal C's URDF collision spheres. Zero: the foot frame is the contact point. Non-zero: the
  /// sphere centres keep their heights too (so a simulator's spheres touch the floor together),
  /// which takes each leg's third degree of freedom: the feet's lateral positions are then left
  /// free and only the longitudinal CoM offset is removed.
  Eigen::Vector3d p_FS = Eigen::Vector3d::Zero();
};

/// Result of balancedStandingPosture.
struct BalancedPosture {
  Eigen::VectorXd joints;           ///< the balanced posture (nj, leg order, rad)
  double foot_shift = 0.0;          ///< d_x: how far every foot moved along the base x axis (m)
  double lateral_foot_shift = 0.0;  ///< d_y: the same along the base y axis (m)
  StandingBalance balance;          ///< CoM and feet at the balanced posture
};

/// Foot and contact-sphere heights of one leg, the quantities legInverseKinematics matches.
struct LegTarget {
  Eigen::Vector3d p_WF = Eigen::Vector3d::Zero();  ///< foot frame origin (3, m)
  double z_sphere = 0.0;  ///< height of the sphere centre (m), used if p_FS is non-zero
};

/// Centre of @p leg's contact sphere (3, world) after forwardKinematics: p_WF + R_WF p_FS.
inline Eigen::Vector3d contactSphereCentre(const RobotModel& model, const RobotData& data,
                                           int leg, const Eigen::Vector3d& p_FS) {
  const SE3 oMf = data.oMi[model.footBody(leg)] * model.footPlacement(leg);
  return oMf.actPoint(p_FS);
}

/// Joint angles of @p leg that reach @p target (base at (0, 0, @p base_height), level), by
/// Newton's method from the leg's angles in @p q_joints (nj; the other legs are untouched).
/// With p_FS = 0 the foot frame origin is matched (x, y, z); otherwise its x and z and the
/// sphere centre's height. Returns false if it does not converge to @p tolerance in
/// @p max_iterations or the Jacobian is singular.
bool legInverseKinematics(const RobotModel& model, int leg, const LegTarget& target,
                          const Eigen::Vector3d& p_FS, double base_height, double tolerance,
                          int max_iterations, Eigen::VectorXd* q_joints);

/// The balanced standing posture nearest to @p q_start (nj) at base height @p base_height (see
/// the file comment). Throws std::invalid_argument for a wrong size or if the iterations do
/// not converge (a posture near a leg singularity).
BalancedPosture balancedStandingPosture(const RobotModel& model,
                                        const Eigen::Ref<const Eigen::VectorXd>& q_start,
                                        double base_height,
                                        const BalancedPostureSettings& settings = {});

}  // namespace legged_nmpc
