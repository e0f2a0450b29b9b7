#include "legged_nmpc/ocp/foot_constraints.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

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

TEST_P(FootConstraintsTest, RowsJacobiansAndRank) {
  const AnymalSetup& a = AnymalSetup::get();
  CentroidalDynamics dyn(a.model, a.legs, GetParam());
  std::mt19937 rng(17);
  const Eigen::Vector4d vz_ref(0.1, -0.2, 0.3, -0.4);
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
      const int n = FootConstraints::linearize(dyn, s, u, contacts, vz_ref, C, D, e, &v, &dv_ds,
                                               &dv_du);
      ASSERT_EQ(n, numFootConstraints(contacts));
      EXPECT_EQ(n, 3 * contacts.numStance() + 4 * contacts.numSwing());
      FootConstraints::Residual h;
      EXPECT_EQ(FootConstraints::evaluate(dyn, s, u, contacts, vz_ref, &h), n);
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
          EXPECT_NEAR(e(row + 3), v_leg.z() - vz_ref(leg), 1e-12);
          row += 4;
        }
      }
      auto fx = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
        FootConstraints::Residual r;
        const int m = FootConstraints::evaluate(dyn, x, u, contacts, vz_ref, &r);
        return r.head(m);
      };
      auto fu = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
        FootConstraints::Residual r;
        const int m = FootConstraints::evaluate(dyn, s, x, contacts, vz_ref, &r);
        return r.head(m);
      };
      EXPECT_LT(relativeError(C.topRows(n), numericalJacobian(fx, s)), 1e-6) << mode;
      EXPECT_LT(relativeError(D.topRows(n), numericalJacobian(fu, u)), 1e-6) << mode;
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(D.topRows(n));
      EXPECT_GT(svd.singularValues()(n - 1), 1e-3) << "D must have full row rank (" << mode << ")";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, FootConstraintsTest,
                         ::testing::Values(CentroidalModelKind::kSingleRigidBody,
                                           CentroidalModelKind::kFullCentroidal),
                         [](const auto& info) {
                           return info.param == CentroidalModelKind::kSingleRigidBody ? "Srbd"
                                                                                      : "Full";
                         });

}  // namespace
}  // namespace legged_nmpc
