/// Tests of the MPC loop (mpc.h) on the real ANYmal C problem.

#include "legged_nmpc/mpc/mpc.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "legged_nmpc/ocp/locomotion_problem.h"
#include "legged_nmpc/ocp/reference/reference_generator.h"
#include "ocp/locomotion_test_setup.h"

namespace legged_nmpc {
namespace {

using test::AnymalSetup;

std::unique_ptr<Mpc> makeMpc(MpcSettings settings = {}) {
  const AnymalSetup& a = AnymalSetup::get();
  return std::make_unique<Mpc>(a.model, a.legs, a.task, a.gaits, settings);
}

// The external-force estimate: a measured CoM velocity e away from the previous plan's after
// the plan's age τ adds gain · m e / τ to the estimate (clamped per axis), and the OCP's
// dynamics use it; gain 0 keeps it at zero.
TEST(MpcTest, ExternalForceEstimateIntegratesTheUnexplainedCoMVelocity) {
  MpcSettings settings;
  settings.external_force_estimate = {0.5, 10.0, 250.0};
  auto mpc = makeMpc(settings);
  const StateVector s = mpc->problem().standingState();
  mpc->update(0.0, s);
  ASSERT_EQ(mpc->info().status, MpcStatus::kOk);
  EXPECT_EQ(mpc->externalForce(), Eigen::Vector3d::Zero());  // no previous plan yet
  PolicySample planned;
  mpc->policy().evaluate(0.01, &planned);
  StateVector measured = s;
  const Eigen::Vector3d e(0.004, -0.001, -0.02);  // m/s, the robot sinks and drifts
  measured.segment<3>(state_index::kComVelocity) =
      planned.x.segment<3>(state_index::kComVelocity) + e;
  mpc->update(0.01, measured);
  ASSERT_EQ(mpc->info().status, MpcStatus::kOk);
  const double m = mpc->problem().mass();
  const Eigen::Vector3d f = mpc->externalForce();
  EXPECT_NEAR(f.x(), 10.0, 1e-9);  // 0.5 m 0.004 / 0.01 ≈ 10.4 N: clamped at 10 N
  EXPECT_NEAR(f.y(), 0.5 * m * -0.001 / 0.01, 1e-6);
  EXPECT_NEAR(f.z(), 0.5 * m * -0.02 / 0.01, 1e-6);  // ≈ −52 N: the robot is heavier
  EXPECT_EQ(mpc->problem().externalForce(), f);
  // The stance feet of the new plan's first interval carry m g − f_z between them.
  double fz_ref = 0.0;
  const InputVector u_ref = mpc->problem().inputReference(0);
  for (int leg = 0; leg < kNumLegs; ++leg) fz_ref += u_ref(input_index::contactForce(leg) + 2);
  EXPECT_NEAR(fz_ref, m * ReferenceGenerator::kGravityAcceleration - f.z(), 1e-9);

  settings.external_force_estimate.gain = 0.0;
  auto off = makeMpc(settings);
  off->update(0.0, s);
  off->update(0.01, measured);
  EXPECT_EQ(off->externalForce(), Eigen::Vector3d::Zero());
}

TEST(MpcTest, StandingUpdatesFollowingThePlanStayConverged) {
  auto mpc = makeMpc();
  StateVector s = mpc->problem().standingState();
  const Policy& p0 = mpc->update(0.0, s);
  ASSERT_EQ(mpc->info().status, MpcStatus::kOk);
  ASSERT_TRUE(p0.valid);
  EXPECT_LT(mpc->info().constraint_violation, 1e-3);
  for (int k = 1; k <= 20; ++k) {
    const double t = 0.01 * k;
    PolicySample sample;
    mpc->policy().evaluate(t, &sample);
    s = sample.x;  // the state follows the plan
    mpc->update(t, s);
    ASSERT_EQ(mpc->info().status, MpcStatus::kOk) << k;
    EXPECT_LT(mpc->info().constraint_violation, 1e-3) << k;
    EXPECT_EQ(mpc->info().sqp_iterations, 1);
  }
  EXPECT_NEAR(mpc->policy().startTime(), 0.2, 1e-12);
}

TEST(MpcTest, TrottingUpdatesFollowingThePlanConverge) {
  auto mpc = makeMpc();
  double t_switch = -1.0;
  ASSERT_EQ(mpc->requestGait("trot", 0.0, &t_switch), MpcStatus::kOk);
  StateVector s = mpc->problem().standingState();
  mpc->update(0.0, s);
  ASSERT_EQ(mpc->info().status, MpcStatus::kOk);
  double theta = 0.0;
  // 0.3 s of trotting after the switch (0.5 s with the default lead: the next stance boundary).
  const int updates = static_cast<int>(std::lround(100.0 * (t_switch + 0.3)));
  ASSERT_GE(updates, 30);
  for (int k = 1; k <= updates; ++k) {
    const double t = 0.01 * k;
    PolicySample sample;
    mpc->policy().evaluate(t, &sample);
    s = sample.x;
    mpc->update(t, s);
    ASSERT_EQ(mpc->info().status, MpcStatus::kOk) << k;
    theta = mpc->info().constraint_violation;
  }
  // θ of the last real-time iterate: the dynamics and foot constraints hold closely.
  EXPECT_LT(theta, 1e-2);
}

TEST(MpcTest, AGaitRequestChangesTheContactFlagsAtTheSwitchTime) {
  auto mpc = makeMpc();
  const StateVector s = mpc->problem().standingState();
  mpc->update(0.0, s);
  double t_switch = -1.0;
  ASSERT_EQ(mpc->requestGait("trot", 0.1, &t_switch), MpcStatus::kOk);
  // The first stance boundary (0.5 s cycle) at or after 0.1 s + the lead.
  ASSERT_GE(t_switch, 0.1 + mpc->settings().gait_switch_lead_time - 1e-9);
  EXPECT_NEAR(t_switch, 0.5, 1e-12);
  mpc->update(0.1, s);
  ASSERT_EQ(mpc->info().status, MpcStatus::kOk);
  const Policy& p = mpc->policy();
  ASSERT_LT(t_switch, p.endTime());
  PolicySample before, after;
  p.evaluate(t_switch - 1e-3, &before);
  p.evaluate(t_switch + 1e-3, &after);
  EXPECT_EQ(before.contacts, ContactFlags::stance());
  EXPECT_EQ(after.contacts, mpc->gaitSchedule().library().at("trot").modes()[0]);
  // A node sits exactly on the switch.
  bool node_on_switch = false;
  for (double t : p.times) node_on_switch = node_on_switch || std::abs(t - t_switch) < 1e-9;
  EXPECT_TRUE(node_on_switch);
  // Swing feet get no planned force after the switch.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (after.contacts.inSwing(leg)) {
      EXPECT_LT(after.u.segment<3>(input_index::contactForce(leg)).norm(), 1e-3) << leg;
    }
  }
}

// The Mpc's gait clock uses settings.gait_switch_lead_time: the returned switch time is the
// one the plan switches at.
TEST(MpcTest, GaitSwitchesKeepTheLeadTimeOfTheSettings) {
  // (lead, switch time of a request at 0.1 s): stance boundaries every 0.5 s.
  for (const auto& [lead, expected] : {std::pair{0.0, 0.5}, {0.3, 0.5}, {0.45, 1.0}}) {
    MpcSettings settings;
    settings.gait_switch_lead_time = lead;
    auto mpc = makeMpc(settings);
    EXPECT_EQ(mpc->gaitSchedule().min_lead_time(), lead);
    const StateVector s = mpc->problem().standingState();
    mpc->update(0.0, s);
    double t_switch = -1.0;
    ASSERT_EQ(mpc->requestGait("trot", 0.1, &t_switch), MpcStatus::kOk);
    EXPECT_NEAR(t_switch, expected, 1e-12) << lead;
    mpc->update(0.1, s);
    ASSERT_EQ(mpc->info().status, MpcStatus::kOk);
    const ContactFlags trot_start = mpc->gaitSchedule().library().at("trot").modes()[0];
    EXPECT_EQ(mpc->modeSchedule().contactFlagsAt(t_switch - 1e-3), ContactFlags::stance());
    EXPECT_EQ(mpc->modeSchedule().contactFlagsAt(t_switch + 1e-3), trot_start) << lead;
  }
  MpcSettings bad;
  bad.gait_switch_lead_time = -0.1;
  EXPECT_THROW(makeMpc(bad), std::invalid_argument);
}

TEST(MpcTest, UnknownGaitIsRejectedNamingTheKnownGaits) {
  auto mpc = makeMpc();
  EXPECT_EQ(mpc->requestGait("gallop", 0.0), MpcStatus::kUnknownGait);
  EXPECT_NE(mpc->lastError().find("gallop"), std::string::npos);
  EXPECT_NE(mpc->lastError().find("trot"), std::string::npos);
  EXPECT_EQ(mpc->requestGait("trot", std::numeric_limits<double>::quiet_NaN()),
            MpcStatus::kInvalidRequest);
}

TEST(MpcTest, CommandsAreClampedAndNaNIsRejected) {
  auto mpc = makeMpc();
  const CommandLimits& limits = mpc->task().commands;
  EXPECT_EQ(mpc->setCommand({0.3, -0.1, 0.2}), MpcStatus::kOk);
  EXPECT_EQ(mpc->setCommand({10.0, -10.0, 10.0}), MpcStatus::kCommandClamped);
  EXPECT_DOUBLE_EQ(mpc->command().forward, limits.max_forward_velocity);
  EXPECT_DOUBLE_EQ(mpc->command().lateral, -limits.max_lateral_velocity);
  EXPECT_DOUBLE_EQ(mpc->command().yaw_rate, limits.max_yaw_rate);
  EXPECT_EQ(mpc->setCommand({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}),
            MpcStatus::kInvalidCommand);
  EXPECT_DOUBLE_EQ(mpc->command().forward, limits.max_forward_velocity);  // kept
}

TEST(MpcTest, ThePolicyIsEvaluableInsideItsWindow) {
  auto mpc = makeMpc();
  mpc->setCommand({0.3, 0.0, 0.0});
  mpc->requestGait("trot", 0.0);
  const Policy& p = mpc->update(0.0, mpc->problem().standingState());
  ASSERT_TRUE(p.valid);
  EXPECT_EQ(p.horizon(), mpc->problem().horizon());
  EXPECT_NEAR(p.endTime() - p.startTime(), mpc->task().horizon, 1e-9);
  PolicySample sample;
  for (double t = p.startTime(); t <= p.endTime(); t += 0.013) {
    p.evaluate(t, &sample);
    EXPECT_FALSE(sample.clamped) << t;
    EXPECT_TRUE(sample.x.allFinite() && sample.u.allFinite()) << t;
    ASSERT_NE(sample.K, nullptr);
    EXPECT_TRUE(sample.K->allFinite());
    EXPECT_EQ(sample.contacts, p.contacts[sample.interval]);
  }
  EXPECT_FALSE(sample.K->isZero());  // feedback gains are filled by default
}

TEST(MpcTest, NonFiniteStateKeepsThePreviousPolicy) {
  auto mpc = makeMpc();
  const StateVector s = mpc->problem().standingState();
  mpc->update(0.0, s);
  const double t0 = mpc->policy().startTime();
  StateVector bad = s;
  bad(0) = std::numeric_limits<double>::quiet_NaN();
  mpc->update(0.01, bad);
  EXPECT_EQ(mpc->info().status, MpcStatus::kNonFiniteState);
  EXPECT_TRUE(mpc->policy().valid);
  EXPECT_EQ(mpc->policy().startTime(), t0);
}

// After updates failed for longer than a horizon, the old plan ended before t: the next update
// starts again from the standing guess with initial_sqp_iterations (a real-time iteration from
// the extrapolated old plan did 1 iteration from a guess metres away, in the wrong gait phase).
TEST(MpcTest, APlanThatEndedBeforeTheUpdateIsNotShiftedButReplacedByAColdStart) {
  MpcSettings settings;
  settings.external_force_estimate.gain = 0.0;
  auto mpc = makeMpc(settings);
  ASSERT_EQ(mpc->requestGait("trot", 0.0), MpcStatus::kOk);
  mpc->setCommand({0.5, 0.0, 0.0});
  const StateVector s = mpc->problem().standingState();
  mpc->update(0.0, s);
  ASSERT_EQ(mpc->info().status, MpcStatus::kOk);
  ASSERT_GT(mpc->info().sqp_iterations, 1);  // the cold start at t = 0
  mpc->update(0.01, s);
  ASSERT_EQ(mpc->info().status, MpcStatus::kOk);
  EXPECT_EQ(mpc->info().sqp_iterations, 1);  // warm: one real-time iteration
  const double end = mpc->policy().endTime();
  mpc->update(end + 0.5, s);
  ASSERT_EQ(mpc->info().status, MpcStatus::kOk);
  EXPECT_GT(mpc->info().sqp_iterations, 1);
  EXPECT_EQ(mpc->policy().startTime(), end + 0.5);
}

// The tracked command (what the reference starts from) moves toward the requested one by
// exactly a·Δt per update, Δt the time since the previous update (also when Δt varies), and
// lands exactly on it; command() stays the request.
TEST(MpcTest, TheTrackedCommandMovesByTheAccelerationLimitTimesTheUpdateInterval) {
  MpcSettings settings;
  settings.command_acceleration = {2.0, 3.0};
  auto mpc = makeMpc(settings);
  const StateVector s = mpc->problem().standingState();
  ASSERT_EQ(mpc->setCommand({0.6, 0.0, 0.0}), MpcStatus::kOk);
  mpc->update(0.0, s);  // the first update: Δt = 0, the robot starts at rest
  EXPECT_EQ(mpc->trackedCommand().forward, 0.0);
  EXPECT_EQ(mpc->command().forward, 0.6);
  double t = 0.0, previous = 0.0;
  int k = 0;
  for (const double dt : {0.01, 0.025, 0.005, 0.01, 0.02, 0.01, 0.04, 0.01, 0.2, 0.01}) {
    t += dt;
    mpc->update(t, s);
    ASSERT_EQ(mpc->info().status, MpcStatus::kOk) << k;
    const double tracked = mpc->trackedCommand().forward;
    EXPECT_NEAR(tracked - previous, std::min(2.0 * dt, 0.6 - previous), 1e-12) << k;
    EXPECT_EQ(mpc->trackedCommand().lateral, 0.0);
    EXPECT_EQ(mpc->trackedCommand().yaw_rate, 0.0);
    EXPECT_EQ(mpc->command().forward, 0.6) << k;  // the request, unchanged
    previous = tracked;
    ++k;
  }
  // Reached exactly: 0.3 s of ramp, the long 0.2 s interval lands on it.
  EXPECT_EQ(mpc->trackedCommand().forward, 0.6);
  // A clock that goes back does not move it (Δt = 0).
  mpc->setCommand({0.0, 0.0, 0.0});
  mpc->update(t - 0.05, s);
  EXPECT_EQ(mpc->trackedCommand().forward, 0.6);
}

// The linear velocity (as a 2-vector) and the yaw rate have their own limits: a combined
// reversal moves (v_x, v_y) by a_lin·Δt along the line between the commands and ω_z by
// a_yaw·Δt, each part reaching its target at its own time.
TEST(MpcTest, LinearVelocityAndYawRateRampWithTheirOwnLimits) {
  MpcSettings settings;
  settings.command_acceleration = {2.0, 4.0};
  auto mpc = makeMpc(settings);
  const StateVector s = mpc->problem().standingState();
  mpc->setCommand({0.4, 0.3, 0.8});
  mpc->update(0.0, s);
  for (int k = 1; k <= 30; ++k) mpc->update(0.01 * k, s);  // 0.3 s: both at the command
  ASSERT_EQ(mpc->trackedCommand().forward, 0.4);
  ASSERT_EQ(mpc->trackedCommand().yaw_rate, 0.8);
  mpc->setCommand({-0.4, -0.3, -0.8});  // |Δv| = 1 → 0.5 s; |Δω| = 1.6 → 0.4 s
  VelocityCommand previous = mpc->trackedCommand();
  for (int k = 31; k <= 85; ++k) {
    mpc->update(0.01 * k, s);
    ASSERT_EQ(mpc->info().status, MpcStatus::kOk) << k;
    const VelocityCommand& c = mpc->trackedCommand();
    const double left_v = std::hypot(-0.4 - previous.forward, -0.3 - previous.lateral);
    const double left_w = std::abs(-0.8 - previous.yaw_rate);
    EXPECT_NEAR(std::hypot(c.forward - previous.forward, c.lateral - previous.lateral),
                std::min(0.02, left_v), 1e-12) << k;
    EXPECT_NEAR(std::abs(c.yaw_rate - previous.yaw_rate), std::min(0.04, left_w), 1e-12) << k;
    EXPECT_NEAR(c.forward * 0.3 - c.lateral * 0.4, 0.0, 1e-15) << k;  // on the line
    if (k == 70) {  // 0.4 s after the request: the yaw rate is there, the velocity is not
      EXPECT_NEAR(c.yaw_rate, -0.8, 1e-12);
      EXPECT_NEAR(c.forward, 0.4 - 0.8 * 0.8, 1e-12);
    }
    previous = c;
  }
  EXPECT_EQ(mpc->trackedCommand().forward, -0.4);
  EXPECT_EQ(mpc->trackedCommand().lateral, -0.3);
  EXPECT_EQ(mpc->trackedCommand().yaw_rate, -0.8);
}

// Clamping applies to the request; the tracked command ramps to the clamped value and never
// beyond it.
TEST(MpcTest, TheTrackedCommandRampsToTheClampedCommand) {
  MpcSettings settings;
  settings.command_acceleration = {5.0, 5.0};
  auto mpc = makeMpc(settings);
  const CommandLimits& limits = mpc->task().commands;
  const StateVector s = mpc->problem().standingState();
  EXPECT_EQ(mpc->setCommand({10.0, 0.0, -10.0}), MpcStatus::kCommandClamped);
  EXPECT_EQ(mpc->command().forward, limits.max_forward_velocity);
  mpc->update(0.0, s);
  for (int k = 1; k <= 40; ++k) {
    mpc->update(0.01 * k, s);
    EXPECT_LE(mpc->trackedCommand().forward, limits.max_forward_velocity);
    EXPECT_GE(mpc->trackedCommand().yaw_rate, -limits.max_yaw_rate);
  }
  EXPECT_EQ(mpc->trackedCommand().forward, limits.max_forward_velocity);
  EXPECT_EQ(mpc->trackedCommand().yaw_rate, -limits.max_yaw_rate);
  // A rejected (NaN) command changes neither.
  EXPECT_EQ(mpc->setCommand({std::nan(""), 0.0, 0.0}), MpcStatus::kInvalidCommand);
  mpc->update(0.41, s);
  EXPECT_EQ(mpc->trackedCommand().forward, limits.max_forward_velocity);
}

// The OCP's reference continues the ramp over the horizon: its velocity at node k is the
// tracked command ramped on by t_k − t (standing, yaw 0: v_com x = v_x).
TEST(MpcTest, TheReferenceRampsOverTheHorizonFromTheTrackedCommand) {
  MpcSettings settings;
  settings.command_acceleration = {2.0, 3.0};
  auto mpc = makeMpc(settings);
  const StateVector s = mpc->problem().standingState();
  mpc->setCommand({1.0, 0.0, 0.0});
  mpc->update(0.0, s);
  mpc->update(0.1, s);
  const double tracked = mpc->trackedCommand().forward;
  ASSERT_NEAR(tracked, 0.2, 1e-12);
  const LocomotionProblem& p = mpc->problem();
  for (int k = 0; k <= p.horizon(); ++k) {
    const double tau = p.nodeTime(k) - 0.1;
    EXPECT_NEAR(p.stateReference(k)(state_index::kComVelocity), std::min(0.2 + 2.0 * tau, 1.0),
                1e-12) << k;
  }
}

// +∞ acceleration is the step of before: a command is tracked in full from the next update.
TEST(MpcTest, InfiniteCommandAccelerationIsAStep) {
  MpcSettings settings;
  settings.command_acceleration = CommandAcceleration{};
  auto mpc = makeMpc(settings);
  const StateVector s = mpc->problem().standingState();
  mpc->setCommand({0.7, -0.2, 0.5});
  mpc->update(0.0, s);
  EXPECT_EQ(mpc->trackedCommand().forward, 0.7);
  EXPECT_EQ(mpc->trackedCommand().lateral, -0.2);
  EXPECT_EQ(mpc->trackedCommand().yaw_rate, 0.5);
  EXPECT_EQ(mpc->problem().stateReference(0)(state_index::kComVelocity), 0.7);
  MpcSettings bad;
  bad.command_acceleration.linear = 0.0;
  EXPECT_THROW(makeMpc(bad), std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
