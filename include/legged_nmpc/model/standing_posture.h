#pragma once
/// @file standing_posture.h
/// A statically balanced standing posture: the joint angles for which the centre of mass lies
/// above the centroid of the feet, so that four equal normal forces m·g/4 — the input reference
/// of the stance OCP (paper §4.2) — hold the robot with zero net torque about the CoM.
///
/// Why it is needed: at the reference toolbox's default joint state (ocs2_defaults.md) ANYmal C's
/// CoM is 9.0 mm behind the centroid of its feet (the base link's own CoM sits 18 mm behind the
/// base origin), so the equal-force stance is not an equilibrium: the planner has to shift
/// ±2.4 % of the weight between front and hind feet and move the joints to keep balance.
///
/// How it is obtained (balancedStandingPosture): the base stays level at the given height, every
/// foot keeps the height it has at the starting posture, and all four feet move by the same
/// horizontal offset d = (d_x, d_y) in the base frame (the stance keeps its shape). Each leg's
/// three joints follow from its foot position by Newton's method on the 3×3 foot Jacobian (exact
/// inverse kinematics; the knee stays on the branch of the starting posture), and d is the root
/// of g(d) = (CoM − feet centroid)_xy at q(d), by Newton's method with a finite-difference 2×2
/// Jacobian (the legs carry mass, so the CoM moves with them: g is not simply d).
/// The lateral part matters too: ANYmal C's CoM is also 0.09 mm right of the symmetry plane, and
/// left uncorrected it costs the stance plan a roll drift and joint velocities of ~7e-4 rad/s.
/// Centring it breaks the left/right mirror symmetry of the posture by about 1e-4 rad.
/// This is a set-up computation (it allocates); the result is written to the robot's config
/// (config/anymal_c/robot.yaml) and a test checks that the config equals it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "legged_nmpc/common/check.h"
#include "legged_nmpc/model/centroidal.h"
#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"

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
inline StandingBalance standingBalance(const RobotModel& model,
                                       const Eigen::Ref<const Eigen::VectorXd>& q_joints,
                                       double base_height) {
  checkSize("standingBalance: q_joints", q_joints.size(), model.nj(), "nj of the model");
  RobotData data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q(2) = base_height;
  q.tail(model.nj()) = q_joints;
  StandingBalance out;
  out.p_WCoM = centerOfMass(model, data, q);  // runs forwardKinematics
  const auto& feet = footPositions(model, data);
  out.p_WF.assign(feet.begin(), feet.end());
  for (const auto& p : out.p_WF) out.p_WFeetCentroid += p / model.numLegs();
  return out;
}

/// Settings of balancedStandingPosture.
struct BalancedPostureSettings {
  double com_tolerance = 1e-9;  ///< stop when |x_CoM − x_centroid| is below this (m)
  double ik_tolerance = 1e-12;  ///< inverse kinematics: foot position error (m)
  int max_iterations = 50;      ///< per loop (Newton on d, Newton per leg)
};

/// Result of balancedStandingPosture.
struct BalancedPosture {
  Eigen::VectorXd joints;       ///< the balanced posture (nj, leg order, rad)
  double foot_shift = 0.0;          ///< d_x: how far every foot moved along the base x axis (m)
  double lateral_foot_shift = 0.0;  ///< d_y: the same along the base y axis (m)
  StandingBalance balance;      ///< CoM and feet at the balanced posture
};

/// Joint angles of @p leg that put its foot at @p p_WF_target (base at (0, 0, @p base_height),
/// level), by Newton's method from the leg's angles in @p q_joints (nj; the other legs are
/// untouched). Returns false if it does not converge to @p tolerance in @p max_iterations or the
/// leg Jacobian is singular.
inline bool legInverseKinematics(const RobotModel& model, int leg,
                                 const Eigen::Vector3d& p_WF_target, double base_height,
                                 double tolerance, int max_iterations,
                                 Eigen::VectorXd* q_joints) {
  RobotData data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q(2) = base_height;
  const int j0 = RobotModel::legJoint(leg, 0);
  for (int it = 0; it < max_iterations; ++it) {
    q.tail(model.nj()) = *q_joints;
    footJacobians(model, data, q);
    const Eigen::Vector3d error = p_WF_target - data.p_WF[leg];
    if (error.norm() < tolerance) return true;
    const Eigen::Matrix3d& J = legJacobian(data, leg);
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(J);
    if (!lu.isInvertible()) return false;
    q_joints->segment<kJointsPerLeg>(j0) += lu.solve(error);
  }
  q.tail(model.nj()) = *q_joints;
  forwardKinematics(model, data, q);
  return (p_WF_target - footPositions(model, data)[leg]).norm() < tolerance;
}

/// The balanced standing posture nearest to @p q_start (nj) at base height @p base_height (see
/// the file comment). Throws std::invalid_argument for a wrong size or if the iterations do
/// not converge (a posture near a leg singularity).
inline BalancedPosture balancedStandingPosture(const RobotModel& model,
                                               const Eigen::Ref<const Eigen::VectorXd>& q_start,
                                               double base_height,
                                               const BalancedPostureSettings& settings = {}) {
  checkSize("balancedStandingPosture: q_start", q_start.size(), model.nj(), "nj of the model");
  const StandingBalance start = standingBalance(model, q_start, base_height);
  // q(d) by inverse kinematics from the start posture, and g(d) = CoM − centroid (x, or x, y).
  auto postureFor = [&](const Eigen::Vector2d& d, Eigen::VectorXd* q) {
    *q = q_start;
    for (int leg = 0; leg < model.numLegs(); ++leg) {
      const Eigen::Vector3d target = start.p_WF[leg] + Eigen::Vector3d(d.x(), d.y(), 0.0);
      if (!legInverseKinematics(model, leg, target, base_height, settings.ik_tolerance,
                                settings.max_iterations, q)) {
        throw std::invalid_argument("balancedStandingPosture: inverse kinematics of leg " +
                                    std::to_string(leg) + " did not converge for a shift of (" +
                                    std::to_string(d.x()) + ", " + std::to_string(d.y()) + ") m");
      }
    }
    return standingBalance(model, *q, base_height);
  };
  auto residual = [](const StandingBalance& b) { return b.comOffset(); };
  // Newton on g(d) with a forward-difference Jacobian (g is nearly linear: the feet move by d,
  // the CoM by the legs' share of it).
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  Eigen::VectorXd q;
  StandingBalance b = start;
  Eigen::Vector2d g = residual(b);
  constexpr double kStep = 1e-4;  // m; g is smooth and nearly linear at this scale
  for (int it = 0; g.cwiseAbs().maxCoeff() >= settings.com_tolerance; ++it) {
    if (it == settings.max_iterations) {
      throw std::invalid_argument(
          "balancedStandingPosture: the CoM offset did not converge (last " +
          std::to_string(g.norm()) + " m)");
    }
    Eigen::Matrix2d J = Eigen::Matrix2d::Identity();
    Eigen::VectorXd q_probe;
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector2d d_probe = d;
      d_probe(i) += kStep;
      J.col(i) = (residual(postureFor(d_probe, &q_probe)) - g) / kStep;
    }
    d -= J.lu().solve(g);
    b = postureFor(d, &q);
    g = residual(b);
  }
  BalancedPosture out;
  out.joints = q.size() == q_start.size() ? q : Eigen::VectorXd(q_start);
  out.foot_shift = d.x();
  out.lateral_foot_shift = d.y();
  out.balance = b;
  return out;
}

}  // namespace legged_nmpc
