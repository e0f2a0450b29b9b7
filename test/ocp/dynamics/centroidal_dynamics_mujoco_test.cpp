// MuJoCo as the physics oracle for the kinematic half of the centroidal dynamics: put the robot
// in a random state in MuJoCo, take MuJoCo's own centroidal momentum (mj_subtreeVel: CoM velocity
// and angular momentum about the CoM of the robot's subtree) as s, and the base twist
// A_b⁻¹ (h − A_j v_j) of the full model must give back the base velocity MuJoCo was set to;
// the CoM and the feet must be MuJoCo's too.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <memory>
#include <random>
#include <string>

#include "legged_nmpc/model/euler_zyx.h"
#include "legged_nmpc/ocp/dynamics/centroidal_dynamics.h"
#include "ocp/centroidal_test_robot.h"

namespace legged_nmpc {
namespace {

using testing::AnymalC;
using testing::randomInput;
using testing::randomState;

struct MujocoDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};

TEST(CentroidalDynamicsMujoco, BaseTwistCoMAndFeetMatchMujoco) {
  const AnymalC r;
  const std::string xml = std::string(LEGGED_NMPC_SOURCE_DIR) + "/urdf/anymal_c.xml";
  char error[1000] = "";
  std::unique_ptr<mjModel, MujocoDeleter> m(mj_loadXML(xml.c_str(), nullptr, error, 1000));
  ASSERT_TRUE(m) << xml << ": " << error;
  std::unique_ptr<mjData, MujocoDeleter> d(mj_makeData(m.get()));
  const int base = mj_name2id(m.get(), mjOBJ_BODY, r.legs.base_link.c_str());
  ASSERT_GE(base, 0);
  const int free_qpos = m->jnt_qposadr[m->body_jntadr[base]];
  const int free_dof = m->jnt_dofadr[m->body_jntadr[base]];
  int joint_qpos[kNumJoints], joint_dof[kNumJoints], foot_body[kNumLegs];
  for (int j = 0; j < kNumJoints; ++j) {
    const std::string& name = r.model.jointNames()[j];
    const int id = mj_name2id(m.get(), mjOBJ_JOINT, name.c_str());
    ASSERT_GE(id, 0) << "joint " << name << " not in " << xml;
    joint_qpos[j] = m->jnt_qposadr[id];
    joint_dof[j] = m->jnt_dofadr[id];
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    foot_body[leg] = mj_name2id(m.get(), mjOBJ_BODY, r.legs.foot_frames[leg].c_str());
    ASSERT_GE(foot_body[leg], 0) << r.legs.foot_frames[leg];
  }

  CentroidalDynamics dyn(r.model, r.legs, CentroidalModelKind::kFullCentroidal);
  const double m_mj = m->body_subtreemass[base];
  EXPECT_NEAR(dyn.mass(), m_mj, 1e-9 * m_mj);

  std::mt19937 rng(1001);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    StateVector s = randomState(r.model, rng);
    const InputVector u = randomInput(rng);
    const Eigen::Vector3d theta = s.segment<3>(state_index::kBaseOrientation);
    const Eigen::Matrix3d R = rotationMatrixZyx(theta);
    const Eigen::Vector3d v_WB(n(rng), n(rng), n(rng)), omega_W(n(rng), n(rng), n(rng));

    // MuJoCo's free joint: position, quaternion (w, x, y, z); velocity: world linear velocity
    // of the body origin, angular velocity in the body frame.
    const Eigen::Quaterniond quat(R);
    for (int i = 0; i < 3; ++i) d->qpos[free_qpos + i] = s(state_index::kBasePosition + i);
    d->qpos[free_qpos + 3] = quat.w();
    d->qpos[free_qpos + 4] = quat.x();
    d->qpos[free_qpos + 5] = quat.y();
    d->qpos[free_qpos + 6] = quat.z();
    const Eigen::Vector3d omega_B = R.transpose() * omega_W;
    for (int i = 0; i < 3; ++i) {
      d->qvel[free_dof + i] = v_WB(i);
      d->qvel[free_dof + 3 + i] = omega_B(i);
    }
    for (int j = 0; j < kNumJoints; ++j) {
      d->qpos[joint_qpos[j]] = s(state_index::kJointPositions + j);
      d->qvel[joint_dof[j]] = u(input_index::kJointVelocities + j);
    }
    mj_forward(m.get(), d.get());
    mj_subtreeVel(m.get(), d.get());
    for (int i = 0; i < 3; ++i) {
      s(state_index::kComVelocity + i) = d->subtree_linvel[3 * base + i];
      s(state_index::kAngularMomentum + i) = d->subtree_angmom[3 * base + i] / m_mj;
    }

    const Eigen::Matrix<double, 6, 1> twist = dyn.baseTwist(s, u);
    EXPECT_LT((twist.head<3>() - v_WB).norm(), 1e-8) << "trial " << trial;
    EXPECT_LT((twist.tail<3>() - omega_W).norm(), 1e-8) << "trial " << trial;
    const StateVector f = dyn.flowMap(s, u);
    EXPECT_LT((f.segment<3>(state_index::kBasePosition) - v_WB).norm(), 1e-8);
    EXPECT_LT((angularVelocityMapWorldZyx(theta) * f.segment<3>(state_index::kBaseOrientation) -
               omega_W)
                  .norm(),
              1e-8);
    const Eigen::Vector3d com_mj(d->subtree_com[3 * base], d->subtree_com[3 * base + 1],
                                 d->subtree_com[3 * base + 2]);
    EXPECT_LT((dyn.comPosition(s) - com_mj).norm(), 1e-10);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Eigen::Vector3d p_mj(d->xpos[3 * foot_body[leg]], d->xpos[3 * foot_body[leg] + 1],
                                 d->xpos[3 * foot_body[leg] + 2]);
      EXPECT_LT((dyn.footPosition(s, leg) - p_mj).norm(), 1e-10) << "leg " << leg;
    }
  }
}

}  // namespace
}  // namespace legged_nmpc
