// Tests of the MuJoCo simulator wrapper (legged_nmpc/sim/mujoco_sim.h) on urdf/scene.xml.
// Oracles: MuJoCo's own arrays (qpos/qvel/ctrl/qfrc_actuator/contacts, read by name), physics
// (weight on the feet = m g at rest, impulse = momentum change, accelerometer = -g at rest),
// twin simulations (bit-identical trajectories) and sample statistics of seeded noise.

#include "legged_nmpc/sim/mujoco_sim.h"
#include "legged_nmpc/common/config.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "allocation_counter.h"
#include "legged_nmpc/model/euler_zyx.h"
#include "legged_nmpc/model/leg_frames.h"

namespace legged_nmpc {
namespace {

using Vector12 = MujocoSim::Vector12;
using Vector18 = MujocoSim::Vector18;

const std::string kSourceDir = LEGGED_NMPC_SOURCE_DIR;
const std::string kScenePath = kSourceDir + "/urdf/scene.xml";
const std::array<std::string, 4> kLegs = {"LF", "RF", "LH", "RH"};
const std::array<std::string, 3> kJoints = {"HAA", "HFE", "KFE"};

Vector12 defaultJoints() {
  static const Vector12 q = loadLegFrames(kSourceDir + "/config/anymal_c/robot.yaml")
                                .default_joint_positions;
  return q;
}

SimSettings defaultSettings() { return SimSettings{}; }

// Joint PD to the default posture on the clean joint readout (the test_robot drop-test gains).
Vector12 standingPd(const MujocoSim& sim, double kp = 300.0, double kd = 10.0) {
  return kp * (defaultJoints() - sim.jointPositions()) - kd * sim.jointVelocities();
}

void runStanding(MujocoSim& sim, double seconds) {
  const long steps = std::lround(seconds / sim.timestep());
  for (long k = 0; k < steps; ++k) ASSERT_EQ(sim.step(standingPd(sim)), SimStatus::kOk);
}

double gravityZ(const MujocoSim& sim) { return sim.mujocoModel()->opt.gravity[2]; }

Eigen::Vector3d totalFootForce(const MujocoSim& sim) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& f_leg : sim.contacts().f_W) f += f_leg;
  return f;
}

int dofOf(const mjModel* m, const std::string& joint) {
  return m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, joint.c_str())];
}

void expectBitIdentical(const MujocoSim& a, const MujocoSim& b) {
  const mjModel* m = a.mujocoModel();
  for (int i = 0; i < m->nq; ++i) ASSERT_EQ(a.mujocoData()->qpos[i], b.mujocoData()->qpos[i]);
  for (int i = 0; i < m->nv; ++i) ASSERT_EQ(a.mujocoData()->qvel[i], b.mujocoData()->qvel[i]);
  ASSERT_EQ(a.time(), b.time());
}

template <typename Fn>
std::string invalidArgumentOf(Fn&& fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument";
  return "";
}

// ----------------------------------------------------------------------------- loading, names
TEST(MujocoSim, JointAndActuatorOrderIsLegOrderByName) {
  MujocoSim sim(kScenePath, defaultSettings());
  const mjModel* m = sim.mujocoModel();
  EXPECT_EQ(sim.timestep(), 0.001);
  // Distinct joint values in leg order must land on the MuJoCo joints of those names.
  Vector18 q = Vector18::Zero();
  q(2) = 1.0;
  for (int i = 0; i < 12; ++i) q(6 + i) = 0.01 * (i + 1);
  sim.reset(q, Vector18::Zero());
  for (int i = 0; i < 12; ++i) {
    const std::string name = kLegs[i / 3] + "_" + kJoints[i % 3];
    const int joint = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    ASSERT_GE(joint, 0) << name;
    EXPECT_EQ(sim.mujocoData()->qpos[m->jnt_qposadr[joint]], q(6 + i)) << name;
    EXPECT_EQ(sim.jointPositions()(i), q(6 + i)) << name;
  }
  // A torque on joint i drives MuJoCo's joint of that name (and only it).
  for (int i = 0; i < 12; ++i) {
    const std::string name = kLegs[i / 3] + "_" + kJoints[i % 3];
    sim.reset(q, Vector18::Zero());
    ASSERT_EQ(sim.step(Vector12::Unit(i) * 10.0), SimStatus::kOk);
    EXPECT_EQ(sim.mujocoData()->qfrc_actuator[dofOf(m, name)], 10.0) << name;
    EXPECT_EQ(sim.appliedTorques(), Vector12::Unit(i) * 10.0) << name;
  }
  EXPECT_EQ(sim.torqueUpperLimits(), Vector12::Constant(80.0));
  EXPECT_EQ(sim.torqueLowerLimits(), Vector12::Constant(-80.0));
  EXPECT_NEAR(sim.totalMass(), 52.13485, 1e-9);
  // Movable: the moved-to simulator carries on.
  MujocoSim moved(std::move(sim));
  EXPECT_EQ(moved.step(Vector12::Zero()), SimStatus::kOk);
  EXPECT_EQ(moved.stepCount(), 2);
}

TEST(MujocoSim, MissingSceneNamesTheFile) {
  const std::string path = kSourceDir + "/urdf/no_such_scene.xml";
  const std::string msg = invalidArgumentOf([&] { MujocoSim sim(path, defaultSettings()); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;
}

TEST(MujocoSim, MalformedSceneReportsMujocosError) {
  const std::string path = std::string(LEGGED_NMPC_BINARY_DIR) + "/malformed_scene_test.mjcf";
  {
    std::ofstream out(path);
    out << "<mujoco><worldbody><body name='b'><geom type='sphere' size='x'/></body>";
  }
  const std::string msg = invalidArgumentOf([&] { MujocoSim sim(path, defaultSettings()); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("MuJoCo could not load it: "), std::string::npos) << msg;
  // MuJoCo's own text follows.
  EXPECT_GT(msg.size(), msg.find("load it: ") + 12) << msg;
}

TEST(MujocoSim, SceneWithoutTheRobotNamesTheMissingObject) {
  const std::string path = std::string(LEGGED_NMPC_BINARY_DIR) + "/floor_only_scene_test.mjcf";
  {
    std::ofstream out(path);
    out << "<mujoco><option timestep='0.001'/><worldbody>"
           "<geom name='floor' type='plane' size='1 1 0.1'/>"
           "<body name='base'><freejoint/><geom type='sphere' size='0.1'/></body>"
           "</worldbody></mujoco>";
  }
  const std::string msg = invalidArgumentOf([&] { MujocoSim sim(path, defaultSettings()); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("no joint named 'LF_HAA'"), std::string::npos) << msg;
}

TEST(MujocoSim, TimestepMismatchIsAnError) {
  SimSettings settings;
  settings.expected_timestep = 0.002;
  const std::string msg = invalidArgumentOf([&] { MujocoSim sim(kScenePath, settings); });
  EXPECT_NE(msg.find("timestep is 0.001 s, expected 0.002 s"), std::string::npos) << msg;
}

TEST(MujocoSim, OutOfRangeSettingsAreRejected) {
  SimSettings friction;
  friction.floor_friction = -0.1;
  EXPECT_NE(invalidArgumentOf([&] { MujocoSim sim(kScenePath, friction); }).find("floor_friction"),
            std::string::npos);
  SimSettings delay;
  delay.actuation_delay_steps = -1;
  EXPECT_NE(invalidArgumentOf([&] { MujocoSim sim(kScenePath, delay); })
                .find("actuation_delay_steps"),
            std::string::npos);
  SimSettings mass;
  mass.base_mass_add = -30.0;  // the MJCF base is 26.37 kg
  EXPECT_NE(invalidArgumentOf([&] { MujocoSim sim(kScenePath, mass); }).find("base_mass_add"),
            std::string::npos);
}

// ----------------------------------------------------------------------------- torque input
TEST(MujocoSim, TorqueOfWrongSizeThrows) {
  MujocoSim sim(kScenePath, defaultSettings());
  sim.resetStanding(defaultJoints());
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(11);
  const std::string msg = invalidArgumentOf([&] { sim.step(tau); });
  EXPECT_NE(msg.find("tau has size 11, expected 12"), std::string::npos) << msg;
  EXPECT_EQ(sim.stepCount(), 0);
}

TEST(MujocoSim, NonFiniteTorqueIsNotAppliedAndReported) {
  MujocoSim a(kScenePath, defaultSettings());
  MujocoSim b(kScenePath, defaultSettings());
  for (MujocoSim* sim : {&a, &b}) {
    sim->resetStanding(defaultJoints());
    for (int k = 0; k < 100; ++k) sim->step(standingPd(*sim));  // a moving, loaded state
  }
  expectBitIdentical(a, b);
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    Vector12 tau = standingPd(a);
    tau(4) = bad;
    EXPECT_EQ(a.step(tau), SimStatus::kNonFiniteTorque);
    EXPECT_EQ(a.lastStatus(), SimStatus::kNonFiniteTorque);
    EXPECT_EQ(b.step(Vector12::Zero()), SimStatus::kOk);
    expectBitIdentical(a, b);
    EXPECT_EQ(a.commandedTorques(), Vector12::Zero());
    EXPECT_EQ(a.appliedTorques(), Vector12::Zero());
    for (int i = 0; i < 12; ++i) EXPECT_EQ(a.mujocoData()->ctrl[i], 0.0);
  }
  // The next valid command is applied again.
  EXPECT_EQ(a.step(standingPd(a)), SimStatus::kOk);
  EXPECT_STREQ(to_string(SimStatus::kNonFiniteTorque), "non_finite_torque");
}

// MuJoCo resets its data when the state diverges (|qvel| > 1e10 here); step() must say so
// instead of silently continuing from the reference configuration.
TEST(MujocoSim, DivergedStateIsReportedAsUnstable) {
  MujocoSim sim(kScenePath, defaultSettings());
  Vector18 q = Vector18::Zero(), v = Vector18::Zero();
  q(2) = 1.0;
  q.tail<12>() = defaultJoints();
  v(8) = 1e12;
  sim.reset(q, v);
  EXPECT_EQ(sim.step(Vector12::Zero()), SimStatus::kUnstable);
  EXPECT_EQ(sim.lastStatus(), SimStatus::kUnstable);
  EXPECT_TRUE(sim.state().v.allFinite());
  EXPECT_STREQ(to_string(SimStatus::kUnstable), "unstable");
  // MuJoCo reset and then integrated one step from its reference state.
  std::printf("time after the reset step: %.6f s\n", sim.time());
  EXPECT_NEAR(sim.time(), sim.timestep(), 1e-12);
  // Stepping on from MuJoCo's reset state is well defined again.
  EXPECT_EQ(sim.step(Vector12::Zero()), SimStatus::kOk);
  // A push in progress is dropped with the reset (it would hit the reset state again).
  sim.reset(q, Vector18::Zero());
  sim.applyPush(Eigen::Vector3d(0.0, 1e13, 0.0), Eigen::Vector3d::Zero(), 0.01);
  EXPECT_EQ(sim.step(Vector12::Zero()), SimStatus::kUnstable);
  EXPECT_EQ(sim.pushStepsRemaining(), 0);
  EXPECT_EQ(sim.step(Vector12::Zero()), SimStatus::kOk);
  EXPECT_LT(sim.state().v.norm(), 1.0);
  // A second divergence without a reset() in between is reported too (MuJoCo's own reset
  // zeroes the warning counters and its check sets one again, so comparing counts before and
  // after the step made every instability after the first look like none).
  sim.applyPush(Eigen::Vector3d(0.0, 1e13, 0.0), Eigen::Vector3d::Zero(), 0.001);
  EXPECT_EQ(sim.step(Vector12::Zero()), SimStatus::kUnstable);
}

TEST(MujocoSim, TorqueSaturatesAtTheMotorLimit) {
  MujocoSim sim(kScenePath, defaultSettings());
  sim.resetStanding(defaultJoints());
  const mjModel* m = sim.mujocoModel();
  Vector12 tau;
  for (int i = 0; i < 12; ++i) tau(i) = (i % 2 == 0 ? 1.0 : -1.0) * (100.0 + 50.0 * i);
  tau(5) = 79.0;  // inside the limit: passes unchanged
  EXPECT_EQ(sim.step(tau), SimStatus::kOk);
  EXPECT_EQ(sim.saturatedJoints(), 11);
  for (int i = 0; i < 12; ++i) {
    const std::string name = kLegs[i / 3] + "_" + kJoints[i % 3];
    const double expected = i == 5 ? 79.0 : (i % 2 == 0 ? 80.0 : -80.0);
    const int act = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    EXPECT_EQ(sim.mujocoData()->ctrl[act], expected) << name;
    EXPECT_EQ(sim.mujocoData()->qfrc_actuator[dofOf(m, name)], expected) << name;
    EXPECT_EQ(sim.appliedTorques()(i), expected) << name;
  }
  EXPECT_EQ(sim.commandedTorques(), tau);  // the command itself is kept for logging
}

// ----------------------------------------------------------------------------- coordinates
TEST(MujocoSim, StateRoundTripsThroughMujocoCoordinates) {
  MujocoSim sim(kScenePath, defaultSettings());
  const mjModel* m = sim.mujocoModel();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> yaw(-3.0, 3.0), tilt(-1.2, 1.2), u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Vector18 q, v;
    for (int i = 0; i < 18; ++i) {
      q(i) = u(rng);
      v(i) = 2.0 * u(rng);
    }
    q(2) += 3.0;  // in the air
    q.segment<3>(3) = Eigen::Vector3d(yaw(rng), tilt(rng), tilt(rng));
    sim.reset(q, v);
    EXPECT_LT((sim.state().q - q).cwiseAbs().maxCoeff(), 1e-12) << trial;
    EXPECT_LT((sim.state().v - v).cwiseAbs().maxCoeff(), 1e-12) << trial;
    EXPECT_EQ(sim.state().time, 0.0);

    // MuJoCo's free joint: quaternion of R_WB = Rz Ry Rx, angular velocity in the body frame.
    const Eigen::Matrix3d R_WB = rotationMatrixZyx<double>(q.segment<3>(3));
    const mjtNum* qpos = sim.mujocoData()->qpos;
    const mjtNum* qvel = sim.mujocoData()->qvel;
    const Eigen::Quaterniond quat_mj(qpos[3], qpos[4], qpos[5], qpos[6]);
    EXPECT_LT((quat_mj.toRotationMatrix() - R_WB).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::Vector3d omega_B_mj(qvel[3], qvel[4], qvel[5]);
    EXPECT_LT((R_WB * omega_B_mj - v.segment<3>(3)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((sim.base().omega_WB_B - omega_B_mj).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((sim.base().omega_WB_W - R_WB * sim.base().omega_WB_B).cwiseAbs().maxCoeff(),
              1e-12);
    EXPECT_LT((Eigen::Vector3d(qvel[0], qvel[1], qvel[2]) - v.head<3>()).cwiseAbs().maxCoeff(),
              1e-15);
    // ZYX Euler from the quaternion reproduces the rotation (and the given angles).
    EXPECT_LT((rotationMatrixZyx<double>(sim.base().theta_WB) -
               sim.base().quat_WB.toRotationMatrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
    EXPECT_LT((sim.base().theta_WB - q.segment<3>(3)).cwiseAbs().maxCoeff(), 1e-12);
    // The IMU site is the base frame here.
    EXPECT_LT((sim.sensors().imu.omega_I - omega_B_mj).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT(sim.sensors().imu.quat_WI.angularDistance(quat_mj), 1e-12);
    // Foot sites: MuJoCo's site positions at this configuration.
    for (int leg = 0; leg < 4; ++leg) {
      const int s = mj_name2id(m, mjOBJ_SITE, (kLegs[leg] + "_FOOT").c_str());
      const Eigen::Vector3d p(sim.mujocoData()->site_xpos[3 * s],
                              sim.mujocoData()->site_xpos[3 * s + 1],
                              sim.mujocoData()->site_xpos[3 * s + 2]);
      EXPECT_EQ(sim.footPositions()[leg], p);
    }
  }
}

// The readouts after a step describe the NEW state: positions move with the readout
// velocities (semi-implicit Euler: p_new = p_old + dt v_new), and the world angular velocity
// is the one whose rotation carries R_old to R_new.
TEST(MujocoSim, ReadoutsAfterAStepAreTheNewStateInWorldCoordinates) {
  MujocoSim sim(kScenePath, defaultSettings());
  Vector18 q = Vector18::Zero(), v = Vector18::Zero();
  q(2) = 3.0;
  q.segment<3>(3) = Eigen::Vector3d(0.4, -0.3, 0.2);
  q.tail<12>() = defaultJoints();
  v.head<3>() = Eigen::Vector3d(0.5, -0.2, 1.0);
  v.segment<3>(3) = Eigen::Vector3d(1.5, -2.0, 3.0);
  sim.reset(q, v);
  for (int k = 0; k < 20; ++k) {
    const SimBaseState before = sim.base();
    const Vector12 q_j_before = sim.jointPositions();
    ASSERT_EQ(sim.step(Vector12::Zero()), SimStatus::kOk);
    const SimBaseState& after = sim.base();
    const double dt = sim.timestep();
    EXPECT_LT(((after.p_WB - before.p_WB) / dt - after.v_WB).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(((sim.jointPositions() - q_j_before) / dt - sim.jointVelocities())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-9);
    const Eigen::AngleAxisd dR(after.quat_WB.toRotationMatrix() *
                               before.quat_WB.toRotationMatrix().transpose());
    const Eigen::Vector3d omega_fd = dR.angle() * dR.axis() / dt;
    EXPECT_LT((omega_fd - after.omega_WB_W).norm(), 1e-6 * after.omega_WB_W.norm()) << k;
    // Euler rates from the angles agree with E_W^-1 omega_W (first order).
    const Eigen::Vector3d rate_fd = (after.theta_WB - before.theta_WB) / dt;
    const Eigen::Vector3d rate =
        eulerZyxRatesFromWorldAngularVelocity<double>(after.theta_WB, after.omega_WB_W);
    EXPECT_LT((rate_fd - rate).norm(), 1e-2 * rate.norm()) << k;
    EXPECT_EQ(sim.state().v.segment<3>(3), after.omega_WB_W);
  }
}

// ----------------------------------------------------------------------------- physics
TEST(MujocoSim, StandsUnderJointPdWithTheWeightOnFourFeet) {
  MujocoSim sim(kScenePath, defaultSettings());
  sim.resetStanding(defaultJoints());
  // The reset puts the lowest foot sphere exactly on the floor.
  double lowest = INFINITY;
  const mjModel* m = sim.mujocoModel();
  for (const std::string& leg : kLegs) {
    const int g = mj_name2id(m, mjOBJ_GEOM, (leg + "_FOOT").c_str());
    lowest = std::min(lowest, sim.mujocoData()->geom_xpos[3 * g + 2] - m->geom_size[3 * g]);
  }
  EXPECT_NEAR(lowest, 0.0, 1e-12);
  EXPECT_NEAR(sim.base().p_WB.z(), sim.standingBaseHeight(defaultJoints()), 1e-15);

  runStanding(sim, 2.0);
  EXPECT_NEAR(sim.time(), 2.0, 1e-9);
  const double weight = -sim.totalMass() * gravityZ(sim);
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_TRUE(sim.contacts().foot_in_contact[leg]) << kLegs[leg];
    EXPECT_TRUE(sim.sensors().foot_contact[leg]) << kLegs[leg];
    // Each foot carries a share of the weight and pushes the robot up.
    EXPECT_GT(sim.contacts().f_W[leg].z(), 0.15 * weight) << kLegs[leg];
    // Independent oracle for the per-leg force mapping: MuJoCo's touch sensor of that foot
    // (normal force inside the site volume; the floor normal is +z).
    const int touch = mj_name2id(m, mjOBJ_SENSOR, (kLegs[leg] + "_FOOT_touch").c_str());
    ASSERT_GE(touch, 0);
    EXPECT_NEAR(sim.contacts().f_W[leg].z(), sim.mujocoData()->sensordata[m->sensor_adr[touch]],
                1e-9 * weight)
        << kLegs[leg];
  }
  const Eigen::Vector3d f = totalFootForce(sim);
  EXPECT_NEAR(f.z(), weight, 0.02 * weight);
  EXPECT_LT(f.head<2>().norm(), 0.01 * weight);
  EXPECT_EQ(sim.contacts().non_foot_contacts, 0);
  // The accelerometer measures -g: +9.81 up, in the (nearly level) body frame.
  const Eigen::Vector3d acc = sim.sensors().imu.acc_I;
  EXPECT_NEAR(acc.z(), -gravityZ(sim), 0.02 * 9.81);
  EXPECT_LT(acc.head<2>().norm(), 0.02 * 9.81);
  EXPECT_LT(sim.base().v_WB.norm(), 1e-3);
  EXPECT_GT(sim.base().p_WB.z(), 0.5);
}

TEST(MujocoSim, LimpRobotFallsOnItsBodyAndTheNonFootContactIsReported) {
  MujocoSim sim(kScenePath, defaultSettings());
  sim.resetStanding(defaultJoints());
  for (int k = 0; k < 2000; ++k) sim.step(Vector12::Zero());
  EXPECT_GT(sim.contacts().non_foot_contacts, 0);
  EXPECT_LT(sim.base().p_WB.z(), 0.35);
}

// Push on the free-floating robot in the air, against an unpushed twin: gravity acts equally on
// both, so the difference of linear momentum is the impulse F T = 100 N x 0.2 s = 20 N s.
TEST(MujocoSim, PushChangesMomentumByTheImpulse) {
  MujocoSim pushed(kScenePath, defaultSettings());
  MujocoSim twin(kScenePath, defaultSettings());
  Vector18 q = Vector18::Zero();
  q(2) = 2.0;
  q.tail<12>() = defaultJoints();
  for (MujocoSim* sim : {&pushed, &twin}) sim->reset(q, Vector18::Zero());
  pushed.applyPush(Eigen::Vector3d(0.0, 100.0, 0.0), Eigen::Vector3d::Zero(), 0.2);
  EXPECT_EQ(pushed.pushStepsRemaining(), 200);
  const int base = mj_name2id(pushed.mujocoModel(), mjOBJ_BODY, "base");
  for (int k = 0; k < 300; ++k) {
    pushed.step(Vector12::Zero());
    twin.step(Vector12::Zero());
    if (k == 99) {
      const Eigen::Vector3d dP = pushed.totalMass() * (pushed.comVelocity() - twin.comVelocity());
      EXPECT_NEAR(dP.y(), 10.0, 0.02 * 10.0);
      EXPECT_EQ(pushed.mujocoData()->xfrc_applied[6 * base + 1], 100.0);
    }
  }
  ASSERT_EQ(pushed.contacts().non_foot_contacts + twin.contacts().non_foot_contacts, 0);
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_FALSE(pushed.contacts().foot_in_contact[leg]);
    EXPECT_EQ(pushed.contacts().f_W[leg], Eigen::Vector3d::Zero());
  }
  EXPECT_EQ(pushed.pushStepsRemaining(), 0);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(pushed.mujocoData()->xfrc_applied[6 * base + k], 0.0);
  const Eigen::Vector3d dP = pushed.totalMass() * (pushed.comVelocity() - twin.comVelocity());
  EXPECT_NEAR(dP.y(), 20.0, 0.02 * 20.0);
  EXPECT_LT(std::abs(dP.x()) + std::abs(dP.z()), 0.02 * 20.0);
  // comVelocity is the CoM velocity of the NEW state: its finite difference over a free-flight
  // step is gravity.
  const Eigen::Vector3d v0 = twin.comVelocity();
  twin.step(Vector12::Zero());
  EXPECT_NEAR((twin.comVelocity().z() - v0.z()) / twin.timestep(), gravityZ(twin), 1e-6);
}

TEST(MujocoSim, AddedBaseMassIncreasesTheWeightOnTheFeet) {
  constexpr double kAdded = 10.0;
  MujocoSim nominal(kScenePath, defaultSettings());
  SimSettings heavier_settings;
  heavier_settings.base_mass_add = kAdded;
  MujocoSim heavier(kScenePath, heavier_settings);
  const mjModel* m0 = nominal.mujocoModel();
  const mjModel* m1 = heavier.mujocoModel();
  const int base = mj_name2id(m0, mjOBJ_BODY, "base");
  EXPECT_NEAR(heavier.totalMass() - nominal.totalMass(), kAdded, 1e-12);
  EXPECT_NEAR(heavier.baseMass() - nominal.baseMass(), kAdded, 1e-12);
  // Same CoM, inertia scaled by the mass ratio.
  const double ratio = heavier.baseMass() / nominal.baseMass();
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(m1->body_ipos[3 * base + k], m0->body_ipos[3 * base + k]);
    EXPECT_NEAR(m1->body_inertia[3 * base + k], ratio * m0->body_inertia[3 * base + k], 1e-14);
  }
  double weight_gain = 0.0;
  for (MujocoSim* sim : {&nominal, &heavier}) {
    sim->resetStanding(defaultJoints());
    runStanding(*sim, 2.0);
    EXPECT_EQ(sim->contacts().non_foot_contacts, 0);
    weight_gain += (sim == &heavier ? 1.0 : -1.0) * totalFootForce(*sim).z();
  }
  EXPECT_NEAR(weight_gain, -kAdded * gravityZ(nominal), 0.05 * kAdded * 9.81);
  // The knob works at run time too.
  nominal.setBaseMassAdd(kAdded);
  EXPECT_NEAR(nominal.totalMass(), heavier.totalMass(), 1e-12);
}

// Standing robot pushed sideways with 0.1 m g for 0.3 s: well inside a 0.8 friction cone,
// beyond a 0.05 one. Returns the mean horizontal foot displacement (m).
constexpr double kLateralForceFraction = 0.1;
constexpr double kLateralPushDuration = 0.3;

double meanFootSlipUnderLateralForce(double mu) {
  SimSettings settings;
  settings.floor_friction = mu;
  MujocoSim sim(kScenePath, settings);
  EXPECT_EQ(sim.floorFriction(), mu);
  const mjModel* m = sim.mujocoModel();
  EXPECT_EQ(m->geom_friction[3 * mj_name2id(m, mjOBJ_GEOM, "floor")], mu);
  for (const std::string& leg : kLegs) {
    EXPECT_EQ(m->geom_friction[3 * mj_name2id(m, mjOBJ_GEOM, (leg + "_FOOT").c_str())], mu);
  }
  sim.resetStanding(defaultJoints());
  runStanding(sim, 1.0);
  // Every foot contact uses the configured coefficient.
  EXPECT_EQ(sim.mujocoData()->ncon, 4);
  for (int c = 0; c < sim.mujocoData()->ncon; ++c) {
    EXPECT_EQ(sim.mujocoData()->contact[c].friction[0], mu);
  }
  const std::array<Eigen::Vector3d, 4> feet = sim.footPositions();
  sim.applyPush(
      Eigen::Vector3d(0.0, -kLateralForceFraction * sim.totalMass() * gravityZ(sim), 0.0),
      Eigen::Vector3d::Zero(), kLateralPushDuration);
  const long steps = std::lround(kLateralPushDuration / sim.timestep());
  for (long k = 0; k < steps; ++k) sim.step(standingPd(sim));
  double slip = 0.0;
  for (int leg = 0; leg < 4; ++leg) slip += (sim.footPositions()[leg] - feet[leg]).head<2>().norm();
  return slip / 4.0;
}

TEST(MujocoSim, FrictionSettingDecidesWhetherTheFeetSlide) {
  // High friction: the feet stay (sub-millimetre motion from the PD legs' compliance).
  EXPECT_LT(meanFootSlipUnderLateralForce(0.8), 1e-3);
  // mu = 0.05: the floor can hold only 0.05 m g, so the robot slides with
  // a = (0.1 - 0.05) g and travels a t^2 / 2 = 2.2 cm in 0.3 s.
  constexpr double kMu = 0.05;
  const double predicted = 0.5 * (kLateralForceFraction - kMu) * 9.81 *
                           kLateralPushDuration * kLateralPushDuration;
  EXPECT_NEAR(meanFootSlipUnderLateralForce(kMu), predicted, 0.3 * predicted);
}

// Runs four twins standing for kSteps (two noisy with the same seed, one noisy with another
// seed, one clean), all driven by the CLEAN readout so that their trajectories stay identical,
// and checks: same seed -> bit-identical readings, other seed -> different readings in every
// channel, sample standard deviation of the white error per channel within 5 % of its std
// (the relative standard error of a sample std of n normal draws is 1/sqrt(2n): 0.7 % for the
// 9000 IMU samples, 0.4 % for the 36000 encoder/torque samples, so 5 % is > 6 standard
// errors), zero mean within 5 standard errors, and ground truth bit-identical to the clean
// twin. The IMU's white error is reading - truth - the sim's current bias; the encoder's
// position error includes the quantization (variance sigma^2 + resolution^2 / 12: the noise,
// about one count wide, dithers the rounding into a uniform error independent of it).
void expectSeededNoiseWithStdDevs(const SimNoiseSettings& noise) {
  SimSettings noisy;
  noisy.sensor_noise = true;
  noisy.noise = noise;
  noisy.noise_seed = 42;
  MujocoSim a(kScenePath, noisy);
  MujocoSim b(kScenePath, noisy);
  SimSettings other_seed = noisy;
  other_seed.noise_seed = 43;
  MujocoSim c(kScenePath, other_seed);
  MujocoSim clean(kScenePath, defaultSettings());
  for (MujocoSim* sim : {&a, &b, &c, &clean}) sim->resetStanding(defaultJoints());

  constexpr int kSteps = 3000;
  // Per channel (gyro, accelerometer, q, v, tau): sum and sum of squares of the white error.
  Eigen::Array<double, 5, 1> sum = Eigen::Array<double, 5, 1>::Zero(), sq = sum;
  Eigen::Array<double, 5, 1> count;
  count << 3, 3, 12, 12, 12;
  count *= kSteps;
  std::array<bool, 5> differs_from_other_seed{};
  for (int k = 0; k < kSteps; ++k) {
    for (MujocoSim* sim : {&a, &b, &c, &clean}) sim->step(standingPd(*sim));
    const SimSensors& y = a.sensors();
    const SimSensors& y_c = c.sensors();
    ASSERT_EQ(y.imu.quat_WI.coeffs(), b.sensors().imu.quat_WI.coeffs());
    ASSERT_EQ(y.imu.omega_I, b.sensors().imu.omega_I);
    ASSERT_EQ(y.imu.acc_I, b.sensors().imu.acc_I);
    ASSERT_EQ(y.q_joints, b.sensors().q_joints);
    ASSERT_EQ(y.v_joints, b.sensors().v_joints);
    ASSERT_EQ(y.tau_joints, b.sensors().tau_joints);
    ASSERT_EQ(a.gyroBias(), b.gyroBias());
    ASSERT_EQ(a.accelBias(), b.accelBias());
    differs_from_other_seed[0] |= y.imu.omega_I != y_c.imu.omega_I;
    differs_from_other_seed[1] |= y.imu.acc_I != y_c.imu.acc_I;
    differs_from_other_seed[2] |= y.q_joints != y_c.q_joints;
    differs_from_other_seed[3] |= y.v_joints != y_c.v_joints;
    differs_from_other_seed[4] |= y.tau_joints != y_c.tau_joints;
    const SimImuReading& truth = a.imuGroundTruth();
    // The orientation is ground truth, never noisy.
    ASSERT_EQ(y.imu.quat_WI.coeffs(), truth.quat_WI.coeffs());
    const std::array<Eigen::VectorXd, 5> err = {
        y.imu.omega_I - truth.omega_I - a.gyroBias(), y.imu.acc_I - truth.acc_I - a.accelBias(),
        y.q_joints - a.jointPositions(), y.v_joints - a.jointVelocities(),
        y.tau_joints - a.appliedTorques()};
    for (int ch = 0; ch < 5; ++ch) {
      sum(ch) += err[ch].sum();
      sq(ch) += err[ch].squaredNorm();
    }
  }
  for (int ch = 0; ch < 5; ++ch) EXPECT_TRUE(differs_from_other_seed[ch]) << "channel " << ch;
  // Ground truth is unaffected by the noise (bit-identical to the noise-free twin).
  expectBitIdentical(a, clean);
  EXPECT_EQ(a.state().q, clean.state().q);
  EXPECT_EQ(a.state().v, clean.state().v);
  EXPECT_EQ(a.jointPositions(), clean.jointPositions());
  EXPECT_EQ(a.jointVelocities(), clean.jointVelocities());
  EXPECT_EQ(a.appliedTorques(), clean.sensors().tau_joints);
  EXPECT_EQ(a.imuGroundTruth().acc_I, clean.sensors().imu.acc_I);
  EXPECT_EQ(a.imuGroundTruth().omega_I, clean.sensors().imu.omega_I);
  EXPECT_EQ(a.imuGroundTruth().quat_WI.coeffs(), clean.sensors().imu.quat_WI.coeffs());
  const double dt = a.timestep() * noise.imu_rate_divider;
  const double res = noise.joint_position_resolution;
  const std::array<double, 5> sigma = {
      noise.gyro.noise_density / std::sqrt(dt), noise.accelerometer.noise_density / std::sqrt(dt),
      std::sqrt(noise.joint_position_noise * noise.joint_position_noise + res * res / 12.0),
      noise.joint_velocity_noise, noise.joint_torque_noise};
  for (int ch = 0; ch < 5; ++ch) {
    const double mean = sum(ch) / count(ch);
    const double std_dev = std::sqrt(sq(ch) / count(ch) - mean * mean);
    EXPECT_NEAR(std_dev, sigma[ch], 0.05 * sigma[ch]) << "channel " << ch;
    EXPECT_LT(std::abs(mean), 5.0 * sigma[ch] / std::sqrt(count(ch))) << "channel " << ch;
  }
  // reset() re-seeds: the first noisy reading and the initial biases repeat.
  a.resetStanding(defaultJoints());
  a.step(Vector12::Zero());
  const Vector12 first = a.sensors().q_joints;
  const Eigen::Vector3d first_gyro = a.sensors().imu.omega_I;
  const Eigen::Vector3d gyro_bias = a.gyroBias(), accel_bias = a.accelBias();
  a.resetStanding(defaultJoints());
  a.step(Vector12::Zero());
  EXPECT_EQ(a.sensors().q_joints, first);
  EXPECT_EQ(a.sensors().imu.omega_I, first_gyro);
  EXPECT_EQ(a.gyroBias(), gyro_bias);
  EXPECT_EQ(a.accelBias(), accel_bias);
}

TEST(MujocoSim, SensorNoiseIsSeededWithTheConfiguredStdDevAndLeavesTheTruthAlone) {
  SimNoiseSettings noise;
  noise.gyro = {6.0e-4, 1.0e-5, 1.0e-3};           // 0.019 rad/s per 1 kHz sample
  noise.accelerometer = {3.0e-3, 1.0e-4, 0.05};    // 0.095 m/s^2 per sample
  noise.joint_position_resolution = 0.0;
  noise.joint_position_noise = 0.003;
  noise.joint_velocity_noise = 0.05;
  noise.joint_torque_noise = 0.5;
  expectSeededNoiseWithStdDevs(noise);
}

// The documented defaults of sim_settings.h (what a scenario's `sensor_noise: true` uses):
// the values of config/anymal_c/sensors.yaml (sensor_model_test.cpp checks they agree).
TEST(MujocoSim, DefaultSensorNoiseHasTheDocumentedStdDevs) {
  const SimNoiseSettings noise;
  EXPECT_EQ(noise.gyro.noise_density, 2.33e-5);
  EXPECT_EQ(noise.gyro.bias_random_walk, 5.8e-7);
  EXPECT_EQ(noise.gyro.initial_bias_std, 2.0e-5);
  EXPECT_EQ(noise.accelerometer.noise_density, 4.17e-4);
  EXPECT_EQ(noise.accelerometer.bias_random_walk, 9.8e-6);
  EXPECT_EQ(noise.accelerometer.initial_bias_std, 1.96e-2);
  EXPECT_EQ(noise.imu_rate_divider, 1);
  EXPECT_EQ(noise.joint_position_resolution, 2.3968e-5);
  EXPECT_EQ(noise.joint_position_noise, 2.4e-5);
  EXPECT_EQ(noise.joint_velocity_noise, 0.01);
  EXPECT_EQ(noise.joint_torque_noise, 0.1);
  EXPECT_EQ(noise.scale, 1.0);
  expectSeededNoiseWithStdDevs(noise);
}

// With a delay of d steps, the delayed sim driven by u_k follows exactly the undelayed sim
// driven by u_{k-d} (zero before), and a torque step appears in qfrc_actuator d steps late.
TEST(MujocoSim, ActuationDelayShiftsTheTorqueByExactlyDSteps) {
  constexpr int kDelay = 3;
  SimSettings delayed_settings;
  delayed_settings.actuation_delay_steps = kDelay;
  MujocoSim delayed(kScenePath, delayed_settings);
  MujocoSim direct(kScenePath, defaultSettings());
  delayed.resetStanding(defaultJoints());
  direct.resetStanding(defaultJoints());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::vector<Vector12> commands;
  for (int k = 0; k < 10; ++k) commands.push_back(Vector12::Zero());
  for (int k = 0; k < 200; ++k) {
    Vector12 tau;
    for (int i = 0; i < 12; ++i) tau(i) = u(rng);
    commands.push_back(tau);
  }
  const int kStepAt = 10;  // first non-zero command
  for (int k = 0; k < static_cast<int>(commands.size()); ++k) {
    delayed.step(commands[k]);
    direct.step(k >= kDelay ? commands[k - kDelay] : Vector12::Zero());
    expectBitIdentical(delayed, direct);
    if (k < kStepAt + kDelay) {
      EXPECT_EQ(delayed.appliedTorques(), Vector12::Zero()) << k;
    } else {
      EXPECT_EQ(delayed.appliedTorques(), commands[k - kDelay]) << k;
    }
    EXPECT_EQ(delayed.commandedTorques(), commands[k]);
  }
}

TEST(MujocoSim, IdenticalInputsGiveBitIdenticalTrajectories) {
  SimSettings settings;
  settings.sensor_noise = true;  // exercised too; the controller reads the noisy sensors
  settings.actuation_delay_steps = 2;
  std::array<std::unique_ptr<MujocoSim>, 2> sims = {
      std::make_unique<MujocoSim>(kScenePath, settings),
      std::make_unique<MujocoSim>(kScenePath, settings)};
  const auto run = [](MujocoSim& sim) {
    sim.resetStanding(defaultJoints(), 0.3, -0.2, 0.5);
    for (int k = 0; k < 1500; ++k) {
      if (k == 500) sim.applyPush(Eigen::Vector3d(60.0, -40.0, 0.0), Eigen::Vector3d(0, 0, 5), 0.1);
      const Vector12 tau = 300.0 * (defaultJoints() - sim.sensors().q_joints) -
                           10.0 * sim.sensors().v_joints;
      sim.step(tau);
    }
  };
  run(*sims[0]);
  run(*sims[1]);
  expectBitIdentical(*sims[0], *sims[1]);
  EXPECT_GT(sims[0]->base().p_WB.z(), 0.45);  // it did something physical: still standing
  // A reset simulation repeats itself too.
  const Vector18 q_end = sims[0]->state().q;
  run(*sims[0]);
  EXPECT_EQ(sims[0]->state().q, q_end);
}

TEST(MujocoSim, StepAndReadoutsAllocateNothing) {
  MujocoSim sim(kScenePath, [] {
    SimSettings s;
    s.sensor_noise = true;
    s.actuation_delay_steps = 4;
    return s;
  }());
  sim.resetStanding(defaultJoints());
  for (int k = 0; k < 10; ++k) sim.step(standingPd(sim));
  Vector12 tau;
  double checksum = 0.0;
  {
    testing::AllocationCounter counter;
    for (int k = 0; k < 200; ++k) {
      if (k == 50) sim.applyPush(Eigen::Vector3d(10.0, 0.0, 0.0), Eigen::Vector3d::Zero(), 0.05);
      tau = 300.0 * (defaultJoints() - sim.sensors().q_joints) - 10.0 * sim.sensors().v_joints;
      sim.step(tau);
      checksum += sim.state().q(2) + sim.contacts().f_W[0].z() + sim.base().theta_WB(0) +
                  sim.sensors().imu.acc_I.z();
    }
    EXPECT_EQ(counter.count(), 0) << "step() or a readout allocated";
  }
  EXPECT_TRUE(std::isfinite(checksum));
}

// ----------------------------------------------------------------------------- knobs, config
TEST(MujocoSim, BadPushArgumentsThrow) {
  MujocoSim sim(kScenePath, defaultSettings());
  EXPECT_THROW(sim.applyPush(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::Zero(), 0.1),
               std::invalid_argument);
  EXPECT_THROW(sim.applyPush(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), -0.1),
               std::invalid_argument);
  EXPECT_THROW(sim.setFloorFriction(0.0), std::invalid_argument);
  sim.applyPush(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero(), 0.0105);
  EXPECT_EQ(sim.pushStepsRemaining(), 11);  // round(duration / dt)
  sim.clearPush();
  EXPECT_EQ(sim.pushStepsRemaining(), 0);
}

TEST(SimSettings, LoadsFromYamlStrictly) {
  const ConfigNode root = ConfigNode::loadString(R"(
sim:
  scene_path: ../../urdf/scene.xml
  floor_friction: 0.5
  base_mass_add: 2.5
  sensor_noise: true
  noise_seed: 7
  actuation_delay_steps: 2
  noise: {joint_encoders: {position_noise: 0.001}, imu: {rate_divider: 4}, scale: 2.0}
)",
                                                 "/work/x/config/anymal_c/sim.yaml");
  const SimSettings s = loadSimSettings(root.child("sim"));
  EXPECT_EQ(s.scene_path, "/work/x/urdf/scene.xml");
  EXPECT_EQ(s.floor_friction, 0.5);
  EXPECT_EQ(s.base_mass_add, 2.5);
  EXPECT_TRUE(s.sensor_noise);
  EXPECT_EQ(s.noise_seed, 7u);
  EXPECT_EQ(s.actuation_delay_steps, 2);
  EXPECT_EQ(s.noise.joint_position_noise, 0.001);
  EXPECT_EQ(s.noise.joint_velocity_noise, SimNoiseSettings{}.joint_velocity_noise);  // default
  EXPECT_EQ(s.noise.imu_rate_divider, 4);
  EXPECT_EQ(s.noise.gyro.noise_density, SimNoiseSettings{}.gyro.noise_density);
  EXPECT_EQ(s.noise.scale, 2.0);
  EXPECT_EQ(s.expected_timestep, 0.001);

  const auto error = [](const std::string& yaml) {
    try {
      loadSimSettings(ConfigNode::loadString(yaml, "sim.yaml"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("floor_fricton: 0.5").find("sim.yaml: key 'floor_fricton': unknown key"),
            std::string::npos);
  EXPECT_NE(error("noise: {gyro: 0.1}").find("key 'noise.gyro': unknown key"), std::string::npos);
  EXPECT_NE(error("floor_friction: high").find("key 'floor_friction'"), std::string::npos);
  EXPECT_NE(error("floor_friction: -1.0").find("floor_friction"), std::string::npos);
  EXPECT_NE(error("noise_seed: -3").find("key 'noise_seed'"), std::string::npos);
  EXPECT_NE(error("noise: {scale: -1}").find("key 'noise.scale'"), std::string::npos);
  EXPECT_NE(error("noise: {imu: {gyro: {noise_density: -1e-5}}}")
                .find("key 'noise.imu.gyro.noise_density'"),
            std::string::npos);
  EXPECT_NE(error("noise: {imu: {rate_divider: 0}}").find("key 'noise.imu.rate_divider'"),
            std::string::npos);
  EXPECT_NE(error("noise: {joint_encoders: {position_resolution: fine}}")
                .find("key 'noise.joint_encoders.position_resolution'"),
            std::string::npos);
}

}  // namespace
}  // namespace legged_nmpc
