#include "legged_nmpc/model/kinematics.h"

#include <gtest/gtest.h>

#include "legged_nmpc/model/configuration.h"
#include "model/model_test_utils.h"

namespace legged_nmpc {
namespace {

using testing::anymalLegs;
using testing::anymalModel;
using testing::MujocoOracle;
using testing::randomConfiguration;
using testing::randomVector;
using testing::relativeError;
using testing::sourcePath;

TEST(Kinematics, BodyPlacementsAndFeetMatchMujoco) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  MujocoOracle mj(sourcePath("urdf/anymal_c.xml"), model);
  std::mt19937 rng(31);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
    mj.set(q, zero, zero);
    const auto& oMi = forwardKinematics(model, data, q);
    for (int b = 0; b < model.numBodies(); ++b) {
      const int id = mj_name2id(mj.m(), mjOBJ_BODY, model.bodyName(b).c_str());
      ASSERT_GE(id, 0) << model.bodyName(b);
      const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(mj.d()->xpos + 3 * id);
      const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> R(mj.d()->xmat + 9 * id);
      EXPECT_LT((oMi[b].p - p).norm(), 1e-12) << model.bodyName(b);
      EXPECT_LT((oMi[b].R - R).norm(), 1e-12) << model.bodyName(b);
    }
    const auto& p_WF = footPositions(model, data);
    for (int leg = 0; leg < model.numLegs(); ++leg) {
      const std::string& foot = anymalLegs().foot_frames[leg];
      EXPECT_LT((p_WF[leg] - mj.sitePosition(foot)).norm(), 1e-12) << foot;
      EXPECT_LT((framePosition(model, data, foot) - p_WF[leg]).norm(), 1e-15);
    }
  }
}

TEST(Kinematics, FootJacobiansMatchMujocoJacSite) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  MujocoOracle mj(sourcePath("urdf/anymal_c.xml"), model);
  std::mt19937 rng(32);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
    mj.set(q, zero, zero);
    const Eigen::MatrixXd T = mj.velocityMap(q);
    const auto& J = footJacobians(model, data, q);
    for (int leg = 0; leg < model.numLegs(); ++leg) {
      const std::string& foot = anymalLegs().foot_frames[leg];
      const Eigen::MatrixXd expected = mj.siteJacobian(foot) * T;
      EXPECT_LT((J[leg] - expected).norm(), 1e-10) << foot << " trial " << trial;
      // The 3x3 block is the leg's own joint columns of the translational rows.
      const Eigen::Matrix3d J_leg = J[leg].block<3, 3>(0, 6 + 3 * leg);
      EXPECT_EQ(legJacobian(data, leg), J_leg);
      // Other legs' joint columns are exactly zero.
      for (int other = 0; other < model.numLegs(); ++other) {
        if (other != leg) {
          EXPECT_EQ(J[leg].middleCols(6 + 3 * other, 3).norm(), 0.0);
        }
      }
    }
  }
}

// [v_F; w_F] = J v against central differences of the foot pose along q (+) eps v.
TEST(Kinematics, FootJacobiansMatchFiniteDifferencesOnTheManifold) {
  const RobotModel& model = anymalModel();
  RobotData data(model), fd(model);
  std::mt19937 rng(33);
  const double eps = 1e-6;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    const auto& J = footJacobians(model, data, q);
    const Eigen::VectorXd q_plus = integrateConfiguration(model, q, v, eps);
    const Eigen::VectorXd q_minus = integrateConfiguration(model, q, v, -eps);
    for (int leg = 0; leg < model.numLegs(); ++leg) {
      const int id = model.footFrameId(leg);
      forwardKinematics(model, fd, q_plus);
      const SE3 plus = framePlacement(model, fd, id);
      forwardKinematics(model, fd, q_minus);
      const SE3 minus = framePlacement(model, fd, id);
      Eigen::Matrix<double, 6, 1> twist_fd;
      twist_fd.head<3>() = (plus.p - minus.p) / (2 * eps);
      // w^ = dR/dt R^T
      const Eigen::Matrix3d W =
          (plus.R - minus.R) / (2 * eps) * framePlacement(model, data, id).R.transpose();
      twist_fd.tail<3>() =
          Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2;
      const Eigen::Matrix<double, 6, 1> twist = J[leg] * v;
      EXPECT_LT((twist - twist_fd).norm() / std::max(1.0, twist.norm()), 1e-6) << "trial " << trial;
    }
  }
}

TEST(Kinematics, BodyTwistsMatchFootJacobian) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  std::mt19937 rng(34);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    forwardKinematics(model, data, q, v);
    const std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> J =
        computeFootJacobians(model, data);
    for (int leg = 0; leg < model.numLegs(); ++leg) {
      // The foot body's twist (own frame), moved to the foot point in world axes.
      const int b = model.footBody(leg);
      const SE3& oMb = data.oMi[b];
      const Eigen::Vector3d w_W = oMb.R * data.v[b].tail<3>();
      const Eigen::Vector3d v_W =
          oMb.R * data.v[b].head<3>() + w_W.cross(data.p_WF[leg] - oMb.p);
      const Eigen::Matrix<double, 6, 1> twist = J[leg] * v;
      EXPECT_LT((twist.head<3>() - v_W).norm(), 1e-12);
      EXPECT_LT((twist.tail<3>() - w_W).norm(), 1e-12);
    }
  }
}

// dJ/dt v = d/dt (J(q(t)) v) along q(t) = q (+) t v with v constant in our coordinates.
TEST(Kinematics, FootBiasAccelerationsMatchFiniteDifferences) {
  const RobotModel& model = anymalModel();
  RobotData data(model), fd(model);
  std::mt19937 rng(35);
  const double eps = 1e-6;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd v = randomVector(model.nv(), rng);
    const std::vector<Eigen::Matrix<double, 6, 1>> bias = footBiasAccelerations(model, data, q, v);
    const std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> J_plus =
        footJacobians(model, fd, integrateConfiguration(model, q, v, eps));
    const std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> J_minus =
        footJacobians(model, fd, integrateConfiguration(model, q, v, -eps));
    for (int leg = 0; leg < model.numLegs(); ++leg) {
      const Eigen::Matrix<double, 6, 1> expected = (J_plus[leg] - J_minus[leg]) * v / (2 * eps);
      EXPECT_LT((bias[leg] - expected).norm() / std::max(1.0, expected.norm()), 1e-6)
          << "trial " << trial << " leg " << leg;
    }
  }
}

TEST(Kinematics, ErrorsNameTheProblem) {
  const RobotModel& model = anymalModel();
  RobotData data(model);
  try {
    forwardKinematics(model, data, Eigen::VectorXd::Zero(17));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q has size 17, expected 18 (nq)"), std::string::npos)
        << e.what();
  }
  try {
    forwardKinematics(model, data, Eigen::VectorXd::Zero(18), Eigen::VectorXd::Zero(19));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("v has size 19, expected 18 (nv)"), std::string::npos)
        << e.what();
  }
  forwardKinematics(model, data, Eigen::VectorXd::Zero(18));
  try {
    framePosition(model, data, "LF_TOE");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no frame named 'LF_TOE'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("anymal_c.urdf"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace legged_nmpc
