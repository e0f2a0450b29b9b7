// The analytic CentroidalDynamics against its straightforward twin built on the rigid-body
// model's algorithms: equal values, and analytic Jacobians equal to the AD Jacobians of the twin.
#include "legged_nmpc/testing/centroidal_dynamics_reference.h"

#include <gtest/gtest.h>

#include <random>

#include "legged_nmpc/ocp/dynamics/centroidal_dynamics.h"
#include "ocp/centroidal_test_robot.h"

namespace legged_nmpc {
namespace {

using testing::AnymalC;
using testing::randomInput;
using testing::randomState;

class CentroidalReference : public ::testing::TestWithParam<CentroidalModelKind> {};

TEST_P(CentroidalReference, AnalyticEqualsAutoDiffOfModelBasedTwin) {
  static const AnymalC r;
  CentroidalDynamics dyn(r.model, r.legs, GetParam());
  CentroidalDynamicsAutoDiff ad(r.model, GetParam(), dyn.comNominalInBase(),
                                dyn.inertiaNominalInBase());
  RobotData data(r.model);
  std::mt19937 rng(801 + static_cast<int>(GetParam()));
  for (int trial = 0; trial < 50; ++trial) {
    const StateVector s = randomState(r.model, rng);
    const InputVector u = randomInput(rng);
    StateVector f, f_ad;
    StateMatrix A, A_ad;
    StateInputMatrix B, B_ad;
    dyn.linearize(s, u, f, A, B);
    ad.linearize(s, u, &f_ad, &A_ad, &B_ad);
    const StateVector f_ref =
        centroidalFlowMapReference<double>(r.model, data, GetParam(), dyn.comNominalInBase(),
                                           dyn.inertiaNominalInBase(), s, u);
    EXPECT_LT((f - f_ref).norm(), 1e-11 * (1 + f.norm())) << "trial " << trial;
    EXPECT_LT((f_ad - f_ref).norm(), 1e-13 * (1 + f.norm()));
    EXPECT_LT((A - A_ad).cwiseAbs().maxCoeff(), 1e-10 * (1 + A.cwiseAbs().maxCoeff()))
        << "trial " << trial << "\n" << (A - A_ad).cwiseAbs().format(Eigen::IOFormat(2));
    EXPECT_LT((B - B_ad).cwiseAbs().maxCoeff(), 1e-10 * (1 + B.cwiseAbs().maxCoeff()))
        << "trial " << trial << "\n" << (B - B_ad).cwiseAbs().format(Eigen::IOFormat(2));
  }
}

INSTANTIATE_TEST_SUITE_P(BothKinds, CentroidalReference,
                         ::testing::Values(CentroidalModelKind::kFullCentroidal,
                                           CentroidalModelKind::kSingleRigidBody),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace legged_nmpc
