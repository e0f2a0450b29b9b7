#include "legged_nmpc/ocp/cost/foot_constraints.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>
#include <string>

#include "ocp/locomotion_test_setup.h"

namespace legged_nmpc {
namespace {

using test::AnymalSetup;
using test::numericalJacobian;
using test::relativeError;

StateVector randomState(std::mt19937& rng) {
  const AnymalSetup& a = AnymalSetup::get();
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  StateVector s;
  for (int i = 0; i < 12; ++i) s(i) = 0.3 * uni(rng);
  s.tail<12>() = a.legs.default_joint_positions;
  for (int i = 12; i < 24; ++i) s(i) += 0.2 * uni(rng);
  s(8) += 0.5;
  return s;
}

InputVector randomInput(std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  InputVector u;
  for (int i = 0; i < 12; ++i) u(i) = 50.0 * uni(rng);
  for (int i = 12; i < 24; ++i) u(i) = uni(rng);
  return u;
}

class FootConstraintsTest : public ::testing::TestWithParam<CentroidalModelKind> {};

// Both the paper's (8b) (k_p = 0) and the row with position feedback (k_p > 0, whose extra
// state dependence k_p ∂z_WF/∂s is what the finite differences check).
TEST_P(FootConstraintsTest, RowsJacobiansAndRank) {
  const AnymalSetup& a = AnymalSetup::get();
  CentroidalDynamics dyn(a.model, a.legs, GetParam());
  std::mt19937 rng(17);
  SwingConstraintReference ref;
  ref.z_velocity << 0.1, -0.2, 0.3, -0.4;
  ref.z_position << 0.05, 0.12, -0.03, 0.08;
  for (const double kp : {0.0, 25.0}) {
    for (const char* mode : {"STANCE", "LF_RH", "RF_LH", "LF_RF_RH", "LH", "FLY"}) {
      const ContactFlags contacts = ContactFlags::parse(mode);
      for (int trial = 0; trial < 5; ++trial) {
        const StateVector s = randomState(rng);
        const InputVector u = randomInput(rng);
        Eigen::MatrixXd C = Eigen::MatrixXd::Zero(16, 24), D = Eigen::MatrixXd::Zero(16, 24);
        Eigen::VectorXd e = Eigen::VectorXd::Zero(16);
        Eigen::Vector3d v;
        Matrix3xState dv_ds;
        Matrix3xInput dv_du;
        Matrix3xState dp_ds;
        const int n = FootConstraints::linearize(dyn, s, u, contacts, ref, kp, C, D, e, &v, &dv_ds,
                                                 &dv_du, &dp_ds);
        ASSERT_EQ(n, numFootConstraints(contacts));
        EXPECT_EQ(n, 3 * contacts.numStance() + 4 * contacts.numSwing());
        FootConstraints::Residual h;
        EXPECT_EQ(FootConstraints::evaluate(dyn, s, u, contacts, ref, kp, &h), n);
        EXPECT_LT((h.head(n) - e.head(n)).cwiseAbs().maxCoeff(), 1e-12);
        // Residual meaning, leg by leg.
        int row = 0;
        for (int leg = 0; leg < 4; ++leg) {
          const Eigen::Vector3d v_leg = dyn.footVelocity(s, u, leg);
          if (contacts.inContact(leg)) {
            EXPECT_LT((e.segment<3>(row) - v_leg).norm(), 1e-12);
            row += 3;
          } else {
            EXPECT_EQ((e.segment<3>(row) - u.segment<3>(3 * leg)).norm(), 0.0);
            // e_zᵀ v − (v^REF + k_p (z^REF − z_WF)): zero exactly when the foot moves towards
            // its height profile at k_p times its height error on top of the profile's velocity.
            const double z_leg = dyn.footPosition(s, leg).z();
            EXPECT_NEAR(e(row + 3),
                        v_leg.z() - (ref.z_velocity(leg) + kp * (ref.z_position(leg) - z_leg)),
                        1e-12);
            row += 4;
          }
        }
        auto fx = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          FootConstraints::Residual r;
          const int m = FootConstraints::evaluate(dyn, x, u, contacts, ref, kp, &r);
          return r.head(m);
        };
        auto fu = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          FootConstraints::Residual r;
          const int m = FootConstraints::evaluate(dyn, s, x, contacts, ref, kp, &r);
          return r.head(m);
        };
        SCOPED_TRACE(std::string(mode) + " kp " + std::to_string(kp));
        EXPECT_LT(relativeError(C.topRows(n), numericalJacobian(fx, s)), 1e-6);
        EXPECT_LT(relativeError(D.topRows(n), numericalJacobian(fu, u)), 1e-6);
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(D.topRows(n));
        EXPECT_GT(svd.singularValues()(n - 1), 1e-3) << "D must have full row rank";
      }
    }
  }
}

// The position term changes only the swing normal-velocity rows, by exactly
// k_p (z_WF − z^REF) in e and k_p ∂z_WF/∂s in C (D unchanged), and it is linear in k_p.
TEST_P(FootConstraintsTest, PositionErrorGainOnlyTouchesTheSwingNormalVelocityRows) {
  const AnymalSetup& a = AnymalSetup::get();
  CentroidalDynamics dyn(a.model, a.legs, GetParam());
  std::mt19937 rng(5);
  SwingConstraintReference ref;
  ref.z_velocity << 0.3, -0.1, 0.2, 0.0;
  ref.z_position << 0.1, 0.02, 0.07, -0.01;
  const ContactFlags contacts = ContactFlags::parse("LF_RH");  // RF, LH swing
  const StateVector s = randomState(rng);
  const InputVector u = randomInput(rng);
  const int n = numFootConstraints(contacts);
  Eigen::MatrixXd C0 = Eigen::MatrixXd::Zero(n, 24), D0 = C0, C1 = C0, D1 = C0;
  Eigen::VectorXd e0 = Eigen::VectorXd::Zero(n), e1 = e0;
  Eigen::Vector3d v;
  Matrix3xState dv_ds, dp_ds;
  Matrix3xInput dv_du;
  const double kp = 12.0;
  FootConstraints::linearize(dyn, s, u, contacts, ref, 0.0, C0, D0, e0, &v, &dv_ds, &dv_du,
                             &dp_ds);
  FootConstraints::linearize(dyn, s, u, contacts, ref, kp, C1, D1, e1, &v, &dv_ds, &dv_du,
                             &dp_ds);
  EXPECT_EQ(D1, D0);
  // Rows: LF 0..2 (stance), RF 3..6 (swing: force 3..5, normal velocity 6), LH 7..10 (10),
  // RH 11..13 (stance).
  for (int r = 0; r < n; ++r) {
    if (r == 6 || r == 10) continue;
    EXPECT_EQ(e1(r), e0(r)) << "row " << r;
    EXPECT_EQ(C1.row(r), C0.row(r)) << "row " << r;
  }
  const int swing_legs[2] = {1, 2};
  const int swing_rows[2] = {6, 10};
  for (int i = 0; i < 2; ++i) {
    const int leg = swing_legs[i], r = swing_rows[i];
    const double z = dyn.footPosition(s, leg).z();
    EXPECT_NEAR(e1(r) - e0(r), kp * (z - ref.z_position(leg)), 1e-12);
    Eigen::MatrixXd dp = Eigen::MatrixXd::Zero(3, 24);
    dyn.footPositionJacobian(s, leg, dp);
    EXPECT_LT((C1.row(r) - C0.row(r) - kp * dp.row(2)).norm(), 1e-12);
    // The height of a swing foot depends on the base height and the leg's own joints.
    EXPECT_NEAR(C1(r, state_index::kBasePosition + 2) - C0(r, state_index::kBasePosition + 2), kp,
                1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, FootConstraintsTest, test::kModelKinds, test::modelKindName);

}  // namespace
}  // namespace legged_nmpc
