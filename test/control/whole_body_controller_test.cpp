// Unit tests of WholeBodyController on numbers: the law term by term (MuJoCo's site Jacobians
// and bias forces as the oracle), feedback gains, statuses, saturation, allocation. The physics
// outcomes in MuJoCo are in whole_body_controller_sim_test.cpp.
#include "legged_nmpc/control/whole_body_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "allocation_counter.h"
#include "control/wbc_test_utils.h"
#include "model/model_test_utils.h"

namespace legged_nmpc {
namespace {

using testing::anymalLegFrames;
using testing::anymalRobotModel;
using testing::constantPolicy;
using testing::repoPath;
using testing::standingInput;
using testing::standingState;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Settings whose law is only −J_legᵀ f (no gains, no bias feed-forward, no ramp).
WbcSettings forceOnlySettings() {
  WbcSettings s;
  s.swing = JointPdGains{};
  s.stance = JointPdGains{};
  s.leg_dynamics_feedforward = false;
  s.swing_acceleration_feedforward = false;
  s.use_feedback_gains = false;
  s.transition_time = 0.0;
  s.max_policy_age = std::numeric_limits<double>::infinity();  // hand-made 1 s policies
  return s;
}

Eigen::VectorXd standingConfiguration() {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(18);
  q(2) = anymalLegFrames().nominal_base_height;
  q.tail<12>() = anymalLegFrames().default_joint_positions;
  return q;
}

// A random but plausible state: base pose near standing, joints near the default posture.
void randomState(std::mt19937& rng, Eigen::VectorXd* q, Eigen::VectorXd* v) {
  std::normal_distribution<double> n(0.0, 1.0);
  *q = standingConfiguration();
  for (int i = 0; i < 3; ++i) (*q)(i) += 0.1 * n(rng);
  (*q)(3) = 3.0 * n(rng);  // any yaw
  (*q)(4) = 0.2 * n(rng);
  (*q)(5) = 0.2 * n(rng);
  for (int j = 0; j < 12; ++j) (*q)(6 + j) += 0.2 * n(rng);
  *v = testing::randomVector(18, rng, 0.5);
}

TEST(WholeBodyController, StanceTorqueIsMinusJacobianTransposeOfForceAsMujocoSees) {
  // ERRATA 8: τ = −J_legᵀ f with f ON the robot and J from MuJoCo's mj_jacSite at the foot
  // sites (our v coordinates: J = J_mj T), on random poses and forces.
  const RobotModel& model = anymalRobotModel();
  testing::MujocoOracle oracle(repoPath("urdf/anymal_c.xml"), model);
  WholeBodyController wbc(model, anymalLegFrames(), forceOnlySettings());
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q, v;
    randomState(rng, &q, &v);
    InputVector u = InputVector::Zero();
    u.head<12>() = testing::randomVector(12, rng, 100.0);
    const Policy policy =
        constantPolicy(StateVector::Zero(), u, ContactFlags::stance(), 0.0, 1.0);
    JointTorques tau;
    ASSERT_EQ(wbc.compute(policy, 0.5, q, v, &tau), WbcStatus::kOk);
    oracle.set(q, v, Eigen::VectorXd::Zero(18));
    const Eigen::MatrixXd T = oracle.velocityMap(q);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(18);
    for (int leg = 0; leg < 4; ++leg) {
      const Eigen::MatrixXd J =
          oracle.siteJacobian(model.legNames()[leg] + "_FOOT").topRows(3) * T;
      expected -= J.transpose() * u.segment<3>(3 * leg);
    }
    // Before saturation: random forces of ~100 N may ask for more than 80 N·m.
    const JointTorques& raw = wbc.info().tau_unsaturated;
    EXPECT_LT((raw - expected.tail<12>()).norm(), 1e-9 * expected.norm()) << "trial " << trial;
  }
}

TEST(WholeBodyController, LegFeedforwardIsTheJointRowsOfMujocoBiasForces) {
  const RobotModel& model = anymalRobotModel();
  testing::MujocoOracle oracle(repoPath("urdf/anymal_c.xml"), model);
  WbcSettings s = forceOnlySettings();
  s.leg_dynamics_feedforward = true;
  WholeBodyController wbc(model, anymalLegFrames(), s);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q, v;
    randomState(rng, &q, &v);
    const Policy policy =
        constantPolicy(StateVector::Zero(), InputVector::Zero(), ContactFlags::fly(), 0.0, 1.0);
    JointTorques tau;
    ASSERT_EQ(wbc.compute(policy, 0.5, q, v, &tau), WbcStatus::kOk);
    oracle.set(q, v, Eigen::VectorXd::Zero(18));
    const Eigen::VectorXd b = oracle.velocityMap(q).transpose() * oracle.bias();
    const JointTorques& raw = wbc.info().tau_unsaturated;
    EXPECT_LT((raw - b.tail<12>()).norm(), 1e-8 * std::max(1.0, b.norm())) << "trial " << trial;
  }
}

TEST(WholeBodyController, SwingLegsArePdOnThePlanAndIgnoreTheirPlannedForce) {
  const RobotModel& model = anymalRobotModel();
  WbcSettings s = forceOnlySettings();
  s.swing.kp = Eigen::Vector3d(300.0, 200.0, 100.0);
  s.swing.kd = Eigen::Vector3d(8.0, 6.0, 4.0);
  s.stance.kp = Eigen::Vector3d(40.0, 30.0, 20.0);
  s.stance.kd = Eigen::Vector3d(2.0, 1.5, 1.0);
  WholeBodyController wbc(model, anymalLegFrames(), s);
  std::mt19937 rng(3);
  Eigen::VectorXd q, v;
  randomState(rng, &q, &v);
  const StateVector x =
      standingState(Eigen::Vector3d(0, 0, 0.5), anymalLegFrames().default_joint_positions);
  InputVector u = InputVector::Zero();
  u.head<12>() = testing::randomVector(12, rng, 50.0);
  u.tail<12>() = testing::randomVector(12, rng, 1.0);
  const ContactFlags contacts = ContactFlags::parse("LF_RH");  // RF, LH swing
  const Policy policy = constantPolicy(x, u, contacts, 0.0, 1.0);
  JointTorques tau;
  ASSERT_EQ(wbc.compute(policy, 0.5, q, v, &tau), WbcStatus::kOk);
  RobotData data(model);
  footJacobians(model, data, q);
  for (int leg = 0; leg < 4; ++leg) {
    const int j0 = 3 * leg;
    const Eigen::Vector3d e_q = x.segment<3>(12 + j0) - q.segment<3>(6 + j0);
    const Eigen::Vector3d e_v = u.segment<3>(12 + j0) - v.segment<3>(6 + j0);
    Eigen::Vector3d expected;
    if (contacts.inContact(leg)) {
      expected = -legJacobian(data, leg).transpose() * u.segment<3>(3 * leg) +
                 s.stance.kp.cwiseProduct(e_q) + s.stance.kd.cwiseProduct(e_v);
    } else {
      expected = s.swing.kp.cwiseProduct(e_q) + s.swing.kd.cwiseProduct(e_v);
    }
    const Eigen::Vector3d raw = wbc.info().tau_unsaturated.segment<3>(j0);
    EXPECT_LT((raw - expected).norm(), 1e-9 * expected.norm()) << "leg " << leg;
    EXPECT_EQ(wbc.info().stance_weight[leg], contacts.inContact(leg) ? 1.0 : 0.0);
  }
}

TEST(WholeBodyController, SwingLegsGetTheirPlannedAccelerationTimesMujocoMassMatrix) {
  // v_j of the plan grows linearly in time (a* = const per joint); the swing legs' torque
  // gains M_leg a* with M_leg the leg's block of MuJoCo's mass matrix; stance legs gain nothing.
  const RobotModel& model = anymalRobotModel();
  testing::MujocoOracle oracle(repoPath("urdf/anymal_c.xml"), model);
  WbcSettings s = forceOnlySettings();
  WholeBodyController without(model, anymalLegFrames(), s);
  s.swing_acceleration_feedforward = true;
  WholeBodyController with(model, anymalLegFrames(), s);
  std::mt19937 rng(13);
  Eigen::VectorXd q, v;
  randomState(rng, &q, &v);
  const Eigen::VectorXd a_plan = testing::randomVector(12, rng, 50.0);
  const ContactFlags contacts = ContactFlags::parse("LF_RH");
  const Policy policy = testing::policyFromFunction(
      0.0, 0.3, 20, [&](double t, StateVector* x, InputVector* u, ContactFlags* c) {
        *x = standingState(q.head<3>(), q.tail<12>());
        u->setZero();
        u->tail<12>() = a_plan * (t + 0.0075);  // t_mid of the interval starting at t
        *c = contacts;
      });
  JointTorques tau_without, tau_with;
  ASSERT_EQ(without.compute(policy, 0.1, q, v, &tau_without), WbcStatus::kOk);
  ASSERT_EQ(with.compute(policy, 0.1, q, v, &tau_with), WbcStatus::kOk);
  oracle.set(q, v, Eigen::VectorXd::Zero(18));
  const Eigen::MatrixXd T = oracle.velocityMap(q);
  const Eigen::MatrixXd M = T.transpose() * oracle.massMatrix() * T;
  for (int leg = 0; leg < 4; ++leg) {
    const int j0 = 3 * leg;
    const Eigen::Vector3d change =
        (with.info().tau_unsaturated - without.info().tau_unsaturated).segment<3>(j0);
    const Eigen::Vector3d expected = contacts.inContact(leg)
                                         ? Eigen::Vector3d::Zero()
                                         : Eigen::Vector3d(M.block<3, 3>(6 + j0, 6 + j0) *
                                                           a_plan.segment<3>(j0));
    EXPECT_LT((change - expected).norm(), 1e-6 * std::max(1.0, expected.norm())) << "leg " << leg;
  }
}

TEST(WholeBodyController, FeedbackGainsAddAPdOnBaseHeightThroughTheForces) {
  // A hand-made K: each of the 4 stance forces gets f_z += (kp Δz_err + kd Δvz_err) / 4 with
  // err = plan − measured, i.e. K(f_z, p_z) = −kp/4, K(f_z, v_com,z) = −kd/4.
  const RobotModel& model = anymalRobotModel();
  const double kp = 2000.0, kd = 200.0;
  WbcSettings s = forceOnlySettings();
  WholeBodyController open_loop(model, anymalLegFrames(), s);
  s.use_feedback_gains = true;
  WholeBodyController closed_loop(model, anymalLegFrames(), s);

  const Eigen::VectorXd q_plan = standingConfiguration();
  const StateVector x = standingState(q_plan.head<3>(), q_plan.tail<12>());
  const InputVector u = standingInput(model.totalMass(), ContactFlags::stance());
  Policy policy = constantPolicy(x, u, ContactFlags::stance(), 0.0, 1.0);
  for (FeedbackGain& K : policy.gains) {
    K.setZero();
    for (int leg = 0; leg < 4; ++leg) {
      K(input_index::contactForce(leg) + 2, state_index::kBasePosition + 2) = -kp / 4.0;
      K(input_index::contactForce(leg) + 2, state_index::kComVelocity + 2) = -kd / 4.0;
    }
  }
  // Measured: base 1 cm low and sinking at 0.1 m/s, everything else as planned.
  Eigen::VectorXd q = q_plan, v = Eigen::VectorXd::Zero(18);
  q(2) -= 0.01;
  v(2) = -0.1;
  JointTorques tau_open, tau_closed;
  ASSERT_EQ(open_loop.compute(policy, 0.5, q, v, &tau_open), WbcStatus::kOk);
  ASSERT_EQ(closed_loop.compute(policy, 0.5, q, v, &tau_closed), WbcStatus::kOk);

  // Independent measured state: v_com from the model's centroidal momentum (a pure base
  // translation moves the CoM with the base).
  RobotData data(model);
  const double vz_com = centroidalMomentum(model, data, q, v)(2) / model.totalMass();
  EXPECT_NEAR(vz_com, -0.1, 1e-12);
  const double df_z = (kp * 0.01 + kd * 0.1) / 4.0;  // 10 N per foot
  footJacobians(model, data, q);
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_NEAR(closed_loop.info().u(3 * leg + 2), u(3 * leg + 2) + df_z, 1e-9);
    const Eigen::Vector3d expected_change =
        -legJacobian(data, leg).transpose() * Eigen::Vector3d(0.0, 0.0, df_z);
    EXPECT_LT((tau_closed - tau_open).segment<3>(3 * leg).isApprox(expected_change, 1e-9)
                  ? 0.0
                  : 1.0,
              0.5)
        << "leg " << leg << ": " << (tau_closed - tau_open).segment<3>(3 * leg).transpose()
        << " vs " << expected_change.transpose();
  }
  // Everything else of u untouched.
  EXPECT_NEAR((closed_loop.info().u - u).norm(), 4.0 * df_z / 2.0, 1e-9);  // sqrt(4 df²) = 2 df
}

TEST(WholeBodyController, FeedbackNeverAsksTheGroundToPull) {
  const RobotModel& model = anymalRobotModel();
  WbcSettings s = forceOnlySettings();
  s.use_feedback_gains = true;
  WholeBodyController wbc(model, anymalLegFrames(), s);
  const Eigen::VectorXd q_plan = standingConfiguration();
  const InputVector u = standingInput(model.totalMass(), ContactFlags::stance());
  Policy policy = constantPolicy(standingState(q_plan.head<3>(), q_plan.tail<12>()), u,
                                 ContactFlags::stance(), 0.0, 1.0);
  for (FeedbackGain& K : policy.gains) {
    K.setZero();
    for (int leg = 0; leg < 4; ++leg) {
      K(input_index::contactForce(leg) + 2, state_index::kBasePosition + 2) = -2000.0 / 4.0;
      K(input_index::contactForce(leg), state_index::kBasePosition + 2) = 100.0;  // some f_x
    }
  }
  Eigen::VectorXd q = q_plan, v = Eigen::VectorXd::Zero(18);
  q(2) += 0.05;  // 5 cm high: f_z = 127.9 − 25 > 0, kept
  JointTorques tau;
  ASSERT_EQ(wbc.compute(policy, 0.5, q, v, &tau), WbcStatus::kOk);
  EXPECT_NEAR(wbc.info().u(2), u(2) - 25.0, 1e-9);
  EXPECT_NEAR(wbc.info().u(0), 5.0, 1e-9);
  q(2) = q_plan(2) + 0.3;  // 30 cm high: f_z = 127.9 − 150 < 0, the whole force is dropped
  ASSERT_EQ(wbc.compute(policy, 0.5, q, v, &tau), WbcStatus::kOk);
  EXPECT_EQ(wbc.info().u.head<12>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT(tau.norm(), 1e-12);
}

TEST(WholeBodyController, FeedbackAngleErrorsTakeTheShortWayRound) {
  const RobotModel& model = anymalRobotModel();
  WbcSettings s = forceOnlySettings();
  s.use_feedback_gains = true;
  WholeBodyController wbc(model, anymalLegFrames(), s);
  Eigen::VectorXd q = standingConfiguration(), v = Eigen::VectorXd::Zero(18);
  q(3) = -M_PI + 0.01;  // measured yaw
  StateVector x = standingState(q.head<3>(), q.tail<12>());
  x(state_index::kBaseOrientation) = M_PI - 0.01;  // planned yaw: 0.02 rad away, not 2π − 0.02
  Policy policy = constantPolicy(x, InputVector::Zero(), ContactFlags::stance(), 0.0, 1.0);
  for (FeedbackGain& K : policy.gains) {
    K.setZero();
    K(input_index::contactForce(0), state_index::kBaseOrientation) = 100.0;
  }
  JointTorques tau;
  ASSERT_EQ(wbc.compute(policy, 0.5, q, v, &tau), WbcStatus::kOk);
  EXPECT_NEAR(wbc.info().u(0), 100.0 * 0.02, 1e-9);
  EXPECT_NEAR(wbc.info().s_measured(state_index::kBasePosition + 2), q(2), 1e-15);
}

TEST(WholeBodyController, WrongSizesThrowNamingExpectedAndGot) {
  WholeBodyController wbc(anymalRobotModel(), anymalLegFrames(), WbcSettings{});
  const Policy policy = constantPolicy(StateVector::Zero(), InputVector::Zero(),
                                       ContactFlags::stance(), 0.0, 1.0);
  JointTorques tau;
  const Eigen::VectorXd q = standingConfiguration(), v = Eigen::VectorXd::Zero(18);
  try {
    wbc.compute(policy, 0.5, Eigen::VectorXd::Zero(17), v, &tau);
    FAIL() << "q of size 17 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q has size 17, expected 18"), std::string::npos)
        << e.what();
  }
  try {
    wbc.compute(policy, 0.5, q, Eigen::VectorXd::Zero(19), &tau);
    FAIL() << "v of size 19 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("v has size 19, expected 18"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(wbc.compute(policy, 0.5, q, v, nullptr), std::invalid_argument);
  LegFrames bad_legs = anymalLegFrames();
  bad_legs.default_joint_positions.resize(11);
  EXPECT_THROW(WholeBodyController(anymalRobotModel(), bad_legs, WbcSettings{}),
               std::invalid_argument);
  WbcSettings bad;
  bad.swing.kd(0) = -1.0;
  EXPECT_THROW(WholeBodyController(anymalRobotModel(), anymalLegFrames(), bad),
               std::invalid_argument);
}

TEST(WholeBodyController, NonFiniteStateGivesFiniteTorquesAndSaysSo) {
  const RobotModel& model = anymalRobotModel();
  WholeBodyController wbc(model, anymalLegFrames(), testing::shippedWbcSettings());
  const Eigen::VectorXd q0 = standingConfiguration();
  const Policy policy =
      constantPolicy(standingState(q0.head<3>(), q0.tail<12>()),
                     standingInput(model.totalMass(), ContactFlags::stance()),
                     ContactFlags::stance(), 0.0, 1.0);
  JointTorques tau;
  Eigen::VectorXd q = q0, v = Eigen::VectorXd::Zero(18);
  ASSERT_EQ(wbc.compute(policy, 0.1, q, v, &tau), WbcStatus::kOk);
  const JointTorques tau_ok = tau;

  // NaN in the base (estimator failure): posture hold on the joints, finite, status.
  q(4) = kNaN;
  EXPECT_EQ(wbc.compute(policy, 0.101, q, v, &tau), WbcStatus::kNonFiniteInput);
  EXPECT_TRUE(tau.allFinite());
  EXPECT_TRUE(wbc.inSafeMode());
  // At the standing posture, the held posture's torque is the standing torque's neighbour.
  EXPECT_LT((tau - tau_ok).norm(), 0.1 * tau_ok.norm());

  // NaN in a joint velocity: nothing to act on, the last finite torque is held.
  const JointTorques held = tau;
  q = q0;
  v(10) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(wbc.compute(policy, 0.102, q, v, &tau), WbcStatus::kNonFiniteInput);
  EXPECT_EQ(tau, held);
  // NaN time.
  v.setZero();
  EXPECT_EQ(wbc.compute(policy, kNaN, q, v, &tau), WbcStatus::kNonFiniteInput);
  EXPECT_TRUE(tau.allFinite());
  // Recovery.
  EXPECT_EQ(wbc.compute(policy, 0.103, q, v, &tau), WbcStatus::kOk);
  EXPECT_FALSE(wbc.inSafeMode());
  EXPECT_LT((tau - tau_ok).norm(), 1e-9);
  EXPECT_EQ(wbc.info().safe_mode_calls, 3);
}

TEST(WholeBodyController, InvalidAndStalePoliciesGiveTheSafeMode) {
  const RobotModel& model = anymalRobotModel();
  WbcSettings s = testing::shippedWbcSettings();
  s.policy_validity = 0.05;
  s.max_policy_age = 0.25;
  WholeBodyController wbc(model, anymalLegFrames(), s);
  const Eigen::VectorXd q = standingConfiguration(), v = Eigen::VectorXd::Zero(18);
  Policy policy =
      constantPolicy(standingState(q.head<3>(), q.tail<12>()),
                     standingInput(model.totalMass(), ContactFlags::stance()),
                     ContactFlags::stance(), 1.0, 1.2);
  JointTorques tau;
  EXPECT_EQ(wbc.compute(policy, 1.1, q, v, &tau), WbcStatus::kOk);
  EXPECT_EQ(wbc.compute(policy, 1.24, q, v, &tau), WbcStatus::kOk);    // within validity
  EXPECT_EQ(wbc.compute(policy, 1.26, q, v, &tau), WbcStatus::kPolicyStale);  // past t_N + 0.05
  EXPECT_TRUE(wbc.inSafeMode());
  EXPECT_EQ(wbc.compute(policy, 0.94, q, v, &tau), WbcStatus::kPolicyStale);  // before t_0 − 0.05
  EXPECT_EQ(wbc.compute(policy, 0.96, q, v, &tau), WbcStatus::kOk);
  policy = constantPolicy(standingState(q.head<3>(), q.tail<12>()),
                          standingInput(model.totalMass(), ContactFlags::stance()),
                          ContactFlags::stance(), 1.0, 2.0);
  EXPECT_EQ(wbc.compute(policy, 1.24, q, v, &tau), WbcStatus::kOk);
  EXPECT_EQ(wbc.compute(policy, 1.26, q, v, &tau), WbcStatus::kPolicyStale);  // age > 0.25 s
  EXPECT_STREQ(to_string(wbc.info().status), "policy_stale");

  Policy never_solved(10);
  EXPECT_EQ(wbc.compute(never_solved, 0.0, q, v, &tau), WbcStatus::kPolicyInvalid);
  EXPECT_TRUE(tau.allFinite());
  policy.inputs[0](5) = kNaN;
  EXPECT_EQ(wbc.compute(policy, 1.01, q, v, &tau), WbcStatus::kPolicyInvalid);
  EXPECT_TRUE(tau.allFinite());
  EXPECT_STREQ(to_string(WbcStatus::kPolicyInvalid), "policy_invalid");
}

TEST(WholeBodyController, SafeModeBlendsFromTheHeldToTheDefaultPosture) {
  const RobotModel& model = anymalRobotModel();
  WbcSettings s = testing::shippedWbcSettings();
  s.leg_dynamics_feedforward = false;
  s.safe_mode.blend_time = 1.0;
  WholeBodyController wbc(model, anymalLegFrames(), s);
  Eigen::VectorXd q = standingConfiguration(), v = Eigen::VectorXd::Zero(18);
  q(6 + 4) += 0.2;  // RF_HFE away from the default posture
  Policy invalid(5);
  JointTorques tau_enter, tau_half, tau_end;
  EXPECT_EQ(wbc.compute(invalid, 3.0, q, v, &tau_enter), WbcStatus::kPolicyInvalid);
  EXPECT_EQ(wbc.compute(invalid, 3.5, q, v, &tau_half), WbcStatus::kPolicyInvalid);
  EXPECT_EQ(wbc.compute(invalid, 5.0, q, v, &tau_end), WbcStatus::kPolicyInvalid);
  const double kp = s.safe_mode.gains.kp(1);
  // Same state each call, so the feed-forward is the same: the PD alone differs.
  EXPECT_NEAR(tau_half(4) - tau_enter(4), -kp * 0.1, 1e-9);  // halfway to the default
  EXPECT_NEAR(tau_end(4) - tau_enter(4), -kp * 0.2, 1e-9);   // at the default
  EXPECT_LT((tau_end - tau_enter).norm(), kp * 0.2 + 1e-9);   // only RF_HFE moves

  // Entered at a non-finite time, the blend starts at the first finite one (it used to count
  // from t = 0 and jump straight to the default posture, a torque step of kp * 0.2 here).
  WholeBodyController late(model, anymalLegFrames(), s);
  JointTorques tau;
  EXPECT_EQ(late.compute(invalid, kNaN, q, v, &tau), WbcStatus::kNonFiniteInput);
  EXPECT_EQ(late.compute(invalid, 3.0, q, v, &tau), WbcStatus::kPolicyInvalid);
  EXPECT_LT((tau - tau_enter).norm(), 1e-9);
  EXPECT_EQ(late.compute(invalid, 3.5, q, v, &tau), WbcStatus::kPolicyInvalid);
  EXPECT_LT((tau - tau_half).norm(), 1e-9);

  // On entry the held posture is the measured one: the torque is pure support feed-forward,
  // −J_legᵀ f_z e_z per foot.
  RobotData data(model);
  footJacobians(model, data, q);
  const Eigen::Vector4d f_z = wbc.info().support_forces;
  for (int leg = 0; leg < 4; ++leg) {
    const Eigen::Vector3d ff =
        -legJacobian(data, leg).transpose() * Eigen::Vector3d(0, 0, f_z(leg));
    EXPECT_LT((tau_enter.segment<3>(3 * leg) - ff).norm(), 1e-9) << "leg " << leg;
  }
}

TEST(WholeBodyController, SafeModeSupportHoldsTheWeightWithoutMomentAboutTheCom) {
  const RobotModel& model = anymalRobotModel();
  WholeBodyController wbc(model, anymalLegFrames(), testing::shippedWbcSettings());
  Eigen::VectorXd q = standingConfiguration(), v = Eigen::VectorXd::Zero(18);
  q(0) = 0.3;
  q(6 + 1) += 0.3;  // LF_HFE: the CoM is not centred over the feet
  const Policy invalid(3);
  JointTorques tau;
  RobotData data(model);
  footJacobians(model, data, q);
  const Eigen::Vector3d com = centerOfMass(model, data, q);
  // The centre of a rectangle lies on both diagonals, so a three-foot triangle holds the CoM only
  // when it is moved inside: here LF_HFE + 0.3 moves it into RF_LH_RH (checked below by the
  // positive forces); in LF_RF_LH it is just outside, and the support must not pull.
  {
    wbc.compute(invalid, 0.0, q, v, ContactFlags::parse("LF_RF_LH"), &tau);
    EXPECT_GE(wbc.info().support_forces.minCoeff(), 0.0);
    EXPECT_EQ(wbc.info().support_forces(3), 0.0);
  }
  for (const char* mode : {"STANCE", "RF_LH_RH"}) {
    const ContactFlags feet = ContactFlags::parse(mode);
    wbc.compute(invalid, 0.0, q, v, feet, &tau);
    const Eigen::Vector4d f = wbc.info().support_forces;
    Eigen::Vector3d wrench = Eigen::Vector3d::Zero();  // [Σ f_z, moment x, moment y]
    for (int leg = 0; leg < 4; ++leg) {
      if (!feet.inContact(leg)) {
        EXPECT_EQ(f(leg), 0.0) << mode;
        continue;
      }
      EXPECT_GT(f(leg), 0.0) << mode;
      const Eigen::Vector3d r = data.p_WF[leg] - com;
      wrench += Eigen::Vector3d(f(leg), r.y() * f(leg), -r.x() * f(leg));
    }
    EXPECT_NEAR(wrench(0), model.totalMass() * kGravity, 1e-3) << mode;
    EXPECT_NEAR(wrench(1), 0.0, 1e-3) << mode;
    EXPECT_NEAR(wrench(2), 0.0, 1e-3) << mode;
  }
}

TEST(WholeBodyController, LateTouchdownGetsNoForceAndTheForceFadesInOnContact) {
  const RobotModel& model = anymalRobotModel();
  WbcSettings s = forceOnlySettings();
  s.transition_time = 0.01;
  s.swing.kp.setConstant(300.0);
  s.use_measured_contacts = true;
  WholeBodyController wbc(model, anymalLegFrames(), s);
  s.use_measured_contacts = false;  // the default: the planned force drives the foot down
  WholeBodyController pushing(model, anymalLegFrames(), s);
  const Eigen::VectorXd q = standingConfiguration(), v = Eigen::VectorXd::Zero(18);
  const StateVector x = standingState(q.head<3>(), q.tail<12>());
  const InputVector u = standingInput(model.totalMass(), ContactFlags::stance());
  const Policy policy = constantPolicy(x, u, ContactFlags::stance(), 0.0, 1.0);
  RobotData data(model);
  footJacobians(model, data, q);
  const Eigen::Vector3d full = -legJacobian(data, 0).transpose() * u.segment<3>(0);
  ContactFlags measured = ContactFlags::stance();
  measured.setContact(0, false);  // LF planned in stance, not touching yet
  JointTorques tau;
  ASSERT_EQ(wbc.compute(policy, 0.100, q, v, measured, &tau), WbcStatus::kOk);
  EXPECT_EQ(wbc.info().stance_weight[0], 0.0);
  EXPECT_LT(tau.head<3>().norm(), 1e-12);  // on the plan's joints: no PD torque, no force
  EXPECT_FALSE(wbc.info().effective_contacts.inContact(0));
  EXPECT_TRUE(wbc.info().planned_contacts.inContact(0));
  JointTorques tau_pushing;
  ASSERT_EQ(pushing.compute(policy, 0.100, q, v, measured, &tau_pushing), WbcStatus::kOk);
  EXPECT_LT((tau_pushing.head<3>() - full).norm(), 1e-9 * full.norm());
  // Touchdown: the weight ramps over 10 ms.
  ASSERT_EQ(wbc.compute(policy, 0.105, q, v, ContactFlags::stance(), &tau), WbcStatus::kOk);
  EXPECT_NEAR(wbc.info().stance_weight[0], 0.5, 1e-9);
  EXPECT_LT((tau.head<3>() - 0.5 * full).norm(), 1e-9 * full.norm());
  ASSERT_EQ(wbc.compute(policy, 0.111, q, v, ContactFlags::stance(), &tau), WbcStatus::kOk);
  EXPECT_EQ(wbc.info().stance_weight[0], 1.0);
  EXPECT_LT((tau.head<3>() - full).norm(), 1e-9 * full.norm());
  // The other legs were in stance throughout.
  EXPECT_EQ(wbc.info().stance_weight[1], 1.0);
}

TEST(WholeBodyController, TorquesSaturateAtTheUrdfLimitAndAreCounted) {
  const RobotModel& model = anymalRobotModel();
  WholeBodyController wbc(model, anymalLegFrames(), forceOnlySettings());
  for (int j = 0; j < 12; ++j) EXPECT_EQ(wbc.torqueLimits()(j), 80.0);
  const Eigen::VectorXd q = standingConfiguration(), v = Eigen::VectorXd::Zero(18);
  InputVector u = standingInput(model.totalMass(), ContactFlags::stance());
  u *= 10.0;  // ~1300 N per foot: far beyond what 80 N·m can make
  const Policy policy = constantPolicy(StateVector::Zero(), u, ContactFlags::stance(), 0.0, 1.0);
  JointTorques tau;
  ASSERT_EQ(wbc.compute(policy, 0.5, q, v, &tau), WbcStatus::kOk);
  const JointTorques& raw = wbc.info().tau_unsaturated;
  int expected_saturated = 0;
  for (int j = 0; j < 12; ++j) {
    EXPECT_LE(std::abs(tau(j)), 80.0);
    if (std::abs(raw(j)) > 80.0) {
      ++expected_saturated;
      EXPECT_EQ(tau(j), std::copysign(80.0, raw(j)));
    } else {
      EXPECT_EQ(tau(j), raw(j));
    }
  }
  EXPECT_GE(expected_saturated, 4);  // at least the knees
  EXPECT_EQ(wbc.info().saturated_joints, expected_saturated);
  ASSERT_EQ(wbc.compute(policy, 0.6, q, v, &tau), WbcStatus::kOk);
  EXPECT_NEAR(wbc.info().saturationFraction(), expected_saturated / 12.0, 1e-12);

  WbcSettings lower = forceOnlySettings();
  lower.torque_limit = 20.0;
  WholeBodyController limited(model, anymalLegFrames(), lower);
  ASSERT_EQ(limited.compute(policy, 0.5, q, v, &tau), WbcStatus::kOk);
  EXPECT_LE(tau.cwiseAbs().maxCoeff(), 20.0);
  EXPECT_EQ(tau.cwiseAbs().maxCoeff(), 20.0);
}

TEST(WholeBodyController, ComputeAllocatesNothing) {
  const RobotModel& model = anymalRobotModel();
  WbcSettings s = testing::shippedWbcSettings();
  s.use_feedback_gains = true;
  WholeBodyController wbc(model, anymalLegFrames(), s);
  std::mt19937 rng(5);
  Eigen::VectorXd q, v;
  randomState(rng, &q, &v);
  Policy policy = constantPolicy(standingState(q.head<3>(), q.tail<12>()),
                                 standingInput(model.totalMass(), ContactFlags::parse("LF_RH")),
                                 ContactFlags::parse("LF_RH"), 0.0, 0.2, 20);
  for (FeedbackGain& K : policy.gains) K.setConstant(0.01);
  Policy invalid(4);
  Eigen::VectorXd q_nan = q;
  q_nan(0) = kNaN;
  JointTorques tau;
  wbc.compute(policy, 0.0, q, v, &tau);  // warm-up
  long allocations = 0;
  {
    testing::AllocationCounter counter;
    for (int i = 0; i < 100; ++i) {
      const double t = 0.001 * i;
      wbc.compute(policy, t, q, v, &tau);
      wbc.compute(policy, t, q, v, ContactFlags::parse("LF"), &tau);
      wbc.compute(policy, t + 1.0, q, v, &tau);  // stale
      wbc.compute(invalid, t, q, v, &tau);
      wbc.compute(policy, t, q_nan, v, &tau);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace legged_nmpc
