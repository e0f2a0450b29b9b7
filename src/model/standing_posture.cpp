// Compiled once in the core: a set-up computation (it allocates), nothing gains from inlining it.
#include "legged_nmpc/model/standing_posture.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

#include "legged_nmpc/common/check.h"
#include "legged_nmpc/model/centroidal.h"
#include "legged_nmpc/model/kinematics.h"

namespace legged_nmpc {

StandingBalance standingBalance(const RobotModel& model,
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

bool legInverseKinematics(const RobotModel& model, int leg, const LegTarget& target,
                          const Eigen::Vector3d& p_FS, double base_height, double tolerance,
                          int max_iterations, Eigen::VectorXd* q_joints) {
  RobotData data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q(2) = base_height;
  const int j0 = RobotModel::legJoint(leg, 0);
  const bool sphere = !p_FS.isZero(0.0);
  for (int it = 0; it <= max_iterations; ++it) {
    q.tail(model.nj()) = *q_joints;
    footJacobians(model, data, q);
    Eigen::Vector3d error = target.p_WF - data.p_WF[leg];
    Eigen::Matrix3d J = legJacobian(data, leg);
    if (sphere) {
      // Row y becomes the sphere centre's height: v_S = v_F + ω × (p_S − p_F).
      const Eigen::Vector3d p_S = contactSphereCentre(model, data, leg, p_FS);
      error.y() = target.z_sphere - p_S.z();
      const Eigen::Matrix3d J_w = data.J_WF[leg].template block<3, kJointsPerLeg>(3, 6 + j0);
      const Eigen::Vector3d r = p_S - data.p_WF[leg];
      // e_zᵀ (ω × r) = (r × e_z)ᵀ ω.
      J.row(1) = J.row(2) + r.cross(Eigen::Vector3d::UnitZ()).transpose() * J_w;
    }
    if (error.norm() < tolerance) return true;
    if (it == max_iterations) break;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(J);
    if (!lu.isInvertible()) return false;
    q_joints->segment<kJointsPerLeg>(j0) += lu.solve(error);
  }
  return false;
}

BalancedPosture balancedStandingPosture(const RobotModel& model,
                                        const Eigen::Ref<const Eigen::VectorXd>& q_start,
                                        double base_height,
                                        const BalancedPostureSettings& settings) {
  checkSize("balancedStandingPosture: q_start", q_start.size(), model.nj(), "nj of the model");
  const StandingBalance start = standingBalance(model, q_start, base_height);
  // q(d) by inverse kinematics from the start posture, and g(d) = CoM − centroid (x, or x, y).
  const bool sphere = !settings.p_FS.isZero(0.0);
  std::vector<double> z_sphere(static_cast<std::size_t>(model.numLegs()), 0.0);
  if (sphere) {
    RobotData data(model);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
    q(2) = base_height;
    q.tail(model.nj()) = q_start;
    forwardKinematics(model, data, q);
    for (int leg = 0; leg < model.numLegs(); ++leg) {
      z_sphere[static_cast<std::size_t>(leg)] =
          contactSphereCentre(model, data, leg, settings.p_FS).z();
    }
  }
  auto postureFor = [&](const Eigen::Vector2d& d, Eigen::VectorXd* q) {
    *q = q_start;
    for (int leg = 0; leg < model.numLegs(); ++leg) {
      LegTarget target;
      target.p_WF = start.p_WF[leg] + Eigen::Vector3d(d.x(), d.y(), 0.0);
      target.z_sphere = z_sphere[static_cast<std::size_t>(leg)];
      if (!legInverseKinematics(model, leg, target, settings.p_FS, base_height,
                                settings.ik_tolerance, settings.max_iterations, q)) {
        throw std::invalid_argument("balancedStandingPosture: inverse kinematics of leg " +
                                    std::to_string(leg) + " did not converge for a shift of (" +
                                    std::to_string(d.x()) + ", " + std::to_string(d.y()) + ") m");
      }
    }
    return standingBalance(model, *q, base_height);
  };
  // With contact spheres the lateral offset is not ours to remove (the feet's y is free).
  auto residual = [&](const StandingBalance& b) {
    Eigen::Vector2d g = b.comOffset();
    if (sphere) g.y() = 0.0;
    return g;
  };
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
    for (int i = 0; i < (sphere ? 1 : 2); ++i) {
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
