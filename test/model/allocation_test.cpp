// After construction of the model and its data, the hot-loop algorithms allocate nothing, in
// double and with a fixed-size AutoDiffScalar.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>  // needs Eigen/Core first

#include "allocation_counter.h"
#include "legged_nmpc/model/model.h"
#include "model/model_test_utils.h"

namespace legged_nmpc {
namespace {

using testing::anymalModel;
using testing::randomConfiguration;
using testing::randomVector;

TEST(ModelAllocation, AlgorithmsAllocateNothing) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  std::mt19937 rng(91);
  const Eigen::VectorXd q = randomConfiguration(model, rng);
  const Eigen::VectorXd v = randomVector(model.nv(), rng), a = randomVector(model.nv(), rng);
  Eigen::Matrix<double, 6, 1> h = Eigen::Matrix<double, 6, 1>::Zero(), twist;
  const int foot_id = model.footFrameId(2);
  Eigen::Vector3d p;
  double sink = 0.0;
  {
    legged_nmpc::testing::AllocationCounter counter;
    forwardKinematics(model, data, q);
    forwardKinematics(model, data, q, v);
    footPositions(model, data);
    p = framePosition(model, data, foot_id);
    footJacobians(model, data, q);
    sink += legJacobian(data, 1)(0, 0);
    sink += footBiasAccelerations(model, data, q, v)[3](2);
    rnea(model, data, q, v, a);
    nonLinearEffects(model, data, q, v);
    computeGeneralizedGravity(model, data, q);
    crba(model, data, q);
    centerOfMass(model, data, q);
    centerOfMass(model, data, q, v);
    centroidalMomentumMatrix(model, data, q);
    h = centroidalMomentum(model, data, q, v);
    twist = baseTwistFromMomentum(model, data, q, h, v.tail(model.nj()));
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_LT((twist - v.head<6>()).norm(), 1e-9);
  EXPECT_TRUE(std::isfinite(sink + p.sum()));
}

TEST(ModelAllocation, AutoDiffPathAllocatesNothing) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 18, 1>>;
  const RobotModel& model = anymalModel();
  RobotDataTpl<AD> data(model);
  std::mt19937 rng(92);
  const Eigen::VectorXd q0 = randomConfiguration(model, rng);
  Eigen::Matrix<AD, 18, 1> q;
  for (int i = 0; i < 18; ++i) q(i) = AD(q0(i), Eigen::Matrix<double, 18, 1>::Unit(i));
  const Eigen::Matrix<AD, 18, 1> v = randomVector(model.nv(), rng).cast<AD>();
  {
    legged_nmpc::testing::AllocationCounter counter;
    forwardKinematics(model, data, q);
    footPositions(model, data);
    centerOfMass(model, data, q);
    centroidalMomentum(model, data, q, v);
    computeBaseTwistFromMomentum(model, data, data.hg, v.tail<12>());
    footJacobians(model, data, q);
    EXPECT_EQ(counter.count(), 0);
  }
}

}  // namespace
}  // namespace legged_nmpc
