#include "legged_nmpc/ocp/cost/soft_constraints.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "legged_nmpc/ocp/locomotion_problem.h"
#include "ocp/locomotion_test_setup.h"

namespace legged_nmpc {
namespace {

using test::AnymalSetup;
using test::numericalJacobian;
using test::relativeError;

SoftConstraints makeSoft(BarrierCurvature curvature, bool pos = true, bool vel = true,
                         bool recenter = false) {
  const AnymalSetup& a = AnymalSetup::get();
  return SoftConstraints(LocomotionProblem::jointLimitsOf(a.model), pos, vel,
                         a.task.friction_cone, a.task.barrier, curvature, recenter);
}

TEST(SoftConstraints, LimitsComeFromTheUrdf) {
  const JointLimits l = LocomotionProblem::jointLimitsOf(AnymalSetup::get().model);
  EXPECT_NEAR(l.position_lower(0), -0.72, 1e-9);  // LF_HAA
  EXPECT_NEAR(l.position_upper(0), 0.49, 1e-9);
  EXPECT_NEAR(l.position_lower(3), -0.49, 1e-9);  // RF_HAA
  EXPECT_NEAR(l.position_upper(3), 0.72, 1e-9);
  for (int j = 0; j < 12; ++j) EXPECT_NEAR(l.velocity(j), 7.5, 1e-9);
}

TEST(SoftConstraints, ExactGradientsAndCurvature) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const ContactFlags contacts = ContactFlags::parse("LF_RF_RH");
  for (BarrierCurvature curvature : {BarrierCurvature::kExact, BarrierCurvature::kGaussNewton}) {
    const SoftConstraints soft = makeSoft(curvature);
    for (int trial = 0; trial < 20; ++trial) {
      StateVector s = StateVector::Zero();
      for (int j = 0; j < 12; ++j) s(12 + j) = 0.8 * uni(rng);  // some outside the HAA range
      InputVector u;
      for (int leg = 0; leg < 4; ++leg) {
        u.segment<3>(3 * leg) << 40 * uni(rng), 40 * uni(rng), 60 + 60 * uni(rng);
      }
      for (int j = 0; j < 12; ++j) u(12 + j) = 9.0 * uni(rng);  // some beyond 7.5 rad/s
      Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(24, 24), R = Eigen::MatrixXd::Zero(24, 24);
      Eigen::VectorXd q = Eigen::VectorXd::Zero(24), r = Eigen::VectorXd::Zero(24);
      const double vs = soft.addStateQuadratic(1.0, s, Q, q);
      const double vu = soft.addInputQuadratic(1.0, u, contacts, R, r);
      EXPECT_NEAR(vs, soft.stateValue(s), 1e-12);
      EXPECT_NEAR(vu, soft.inputValue(u, contacts), 1e-12);
      const auto fs = [&](const Eigen::VectorXd& x) {
        return Eigen::VectorXd::Constant(1, soft.stateValue(x));
      };
      const auto fu = [&](const Eigen::VectorXd& x) {
        return Eigen::VectorXd::Constant(1, soft.inputValue(x, contacts));
      };
      EXPECT_LT(relativeError(q.transpose(), numericalJacobian(fs, s)), 1e-6);
      EXPECT_LT(relativeError(r.transpose(), numericalJacobian(fu, u)), 1e-6);
      // Hessians from differences of the gradients.
      const auto gs = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
        Eigen::MatrixXd H = Eigen::MatrixXd::Zero(24, 24);
        Eigen::VectorXd g = Eigen::VectorXd::Zero(24);
        soft.addStateQuadratic(1.0, x, H, g);
        return g;
      };
      const auto gu = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
        Eigen::MatrixXd H = Eigen::MatrixXd::Zero(24, 24);
        Eigen::VectorXd g = Eigen::VectorXd::Zero(24);
        soft.addInputQuadratic(1.0, x, contacts, H, g);
        return g;
      };
      // Joint limits are linear constraints: Gauss-Newton = exact Hessian.
      EXPECT_LT(relativeError(Q, numericalJacobian(gs, s)), 1e-6);
      const Eigen::MatrixXd R_fd = numericalJacobian(gu, u);
      EXPECT_LT(relativeError(R.bottomRightCorner(12, 12), R_fd.bottomRightCorner(12, 12)), 1e-6);
      if (curvature == BarrierCurvature::kExact) {
        EXPECT_LT(relativeError(R, R_fd), 1e-6);
      } else {
        // The Gauss-Newton cone Hessian is PSD and below the exact one.
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gn(R);
        EXPECT_GT(gn.eigenvalues().minCoeff(), -1e-12);
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> diff(0.5 * (R_fd + R_fd.transpose()) - R);
        EXPECT_GT(diff.eigenvalues().minCoeff(), -1e-6);
      }
      // The swing foot (LH) has no friction cone term.
      EXPECT_EQ(r.segment<3>(6).norm(), 0.0);
    }
  }
}

TEST(SoftConstraints, SwitchesAndFrictionMargin) {
  const SoftConstraints off = makeSoft(BarrierCurvature::kGaussNewton, false, false);
  StateVector s = StateVector::Zero();
  s(12) = 5.0;  // far outside the HAA range
  EXPECT_EQ(off.stateValue(s), 0.0);
  InputVector u = InputVector::Zero();
  u(12) = 20.0;
  EXPECT_EQ(off.inputValue(u, ContactFlags::fly()), 0.0);
  const SoftConstraints on = makeSoft(BarrierCurvature::kGaussNewton);
  // Beyond the upper HAA limit the penalty pushes back (positive gradient and curvature).
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(24, 24);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(24);
  on.addStateQuadratic(1.0, s, Q, q);
  EXPECT_GT(q(12), 0.0);
  EXPECT_GT(Q(12, 12), 0.0);
  Q.setZero();
  q.setZero();
  off.addStateQuadratic(1.0, s, Q, q);
  EXPECT_EQ(q.norm() + Q.norm(), 0.0);
  // Margin μ_c f_z − sqrt(f_x² + f_y² + ε): f = (3, 4, 100) → 50 − sqrt(50).
  u.setZero();
  for (int leg = 0; leg < 4; ++leg) u.segment<3>(3 * leg) << 3.0, 4.0, 100.0;
  u(5) = 30.0;  // RF has the smallest margin: 15 − sqrt(50)
  EXPECT_NEAR(on.frictionMargin(u, ContactFlags::stance()), 15.0 - std::sqrt(50.0), 1e-12);
  EXPECT_NEAR(on.frictionMargin(u, ContactFlags::parse("LF_LH")), 50.0 - std::sqrt(50.0), 1e-12);
  EXPECT_TRUE(std::isinf(on.frictionMargin(u, ContactFlags::fly())));
}

TEST(SoftConstraints, RecenteredPenaltyIsFlatAtTheReference) {
  // P_c(z) = P(z) − P(z_ref) − ∇P(z_ref)ᵀ(z − z_ref): zero value and gradient at the
  // reference, the same curvature, exact gradients elsewhere, non-negative (P is convex).
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const ContactFlags contacts = ContactFlags::parse("LF_RF_LH");
  const SoftConstraints plain = makeSoft(BarrierCurvature::kGaussNewton);
  const SoftConstraints soft = makeSoft(BarrierCurvature::kGaussNewton, true, true, true);
  ASSERT_TRUE(soft.recentered());
  StateVector s_ref = StateVector::Zero();
  s_ref.tail<12>() = AnymalSetup::get().legs.default_joint_positions;
  InputVector u_ref = InputVector::Zero();
  for (int leg : {0, 1, 2}) u_ref(3 * leg + 2) = 52.13 * 9.81 / 3.0;
  // At the reference: no value, no gradient (the plain barrier has both).
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(24, 24), R = Eigen::MatrixXd::Zero(24, 24);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(24), r = Eigen::VectorXd::Zero(24);
  EXPECT_NEAR(soft.addStateQuadratic(1.0, s_ref, s_ref, Q, q), 0.0, 1e-14);
  EXPECT_NEAR(soft.addInputQuadratic(1.0, u_ref, u_ref, contacts, R, r), 0.0, 1e-14);
  EXPECT_LT(q.norm() + r.norm(), 1e-14);
  EXPECT_EQ(soft.stateValue(s_ref, s_ref), 0.0);
  EXPECT_EQ(soft.inputValue(u_ref, u_ref, contacts), 0.0);
  StateVector g_s;
  InputVector g_u;
  plain.stateGradient(s_ref, &g_s);
  plain.inputGradient(u_ref, contacts, &g_u);
  EXPECT_GT(std::abs(g_u(2)), 1e-4);   // the cone pushes f_z up at m·g/3
  EXPECT_GT(std::abs(g_s(12)), 5e-4);  // LF_HAA sits off the middle of its range
  for (int trial = 0; trial < 10; ++trial) {
    StateVector s = s_ref;
    for (int j = 0; j < 12; ++j) s(12 + j) += 0.5 * uni(rng);
    InputVector u = u_ref;
    for (int i = 0; i < 24; ++i) u(i) += (i < 12 ? 40.0 : 8.0) * uni(rng);
    Eigen::MatrixXd Qc = Eigen::MatrixXd::Zero(24, 24), Qp = Qc, Rc = Qc, Rp = Qc;
    Eigen::VectorXd qc = Eigen::VectorXd::Zero(24), qp = qc, rc = qc, rp = qc;
    const double vs = soft.addStateQuadratic(1.0, s, s_ref, Qc, qc);
    const double vu = soft.addInputQuadratic(1.0, u, u_ref, contacts, Rc, rc);
    plain.addStateQuadratic(1.0, s, Qp, qp);
    plain.addInputQuadratic(1.0, u, contacts, Rp, rp);
    EXPECT_NEAR(vs, soft.stateValue(s, s_ref), 1e-12);
    EXPECT_NEAR(vu, soft.inputValue(u, u_ref, contacts), 1e-12);
    EXPECT_GE(vs, 0.0);
    EXPECT_GE(vu, 0.0);
    EXPECT_EQ(Qc, Qp);
    EXPECT_EQ(Rc, Rp);
    const auto fs = [&](const Eigen::VectorXd& x) {
      return Eigen::VectorXd::Constant(1, soft.stateValue(x, s_ref));
    };
    const auto fu = [&](const Eigen::VectorXd& x) {
      return Eigen::VectorXd::Constant(1, soft.inputValue(x, u_ref, contacts));
    };
    EXPECT_LT(relativeError(qc.transpose(), numericalJacobian(fs, s)), 1e-6);
    EXPECT_LT(relativeError(rc.transpose(), numericalJacobian(fu, u)), 1e-6);
  }
  // Without recentering the reference overloads are the plain penalties.
  const StateVector s = s_ref + StateVector::Constant(0.1);
  EXPECT_EQ(plain.stateValue(s, s_ref), plain.stateValue(s));
  EXPECT_EQ(plain.inputValue(u_ref, InputVector::Zero(), contacts),
            plain.inputValue(u_ref, contacts));
}

}  // namespace
}  // namespace legged_nmpc
