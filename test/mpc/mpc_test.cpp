/// Tests of the MPC loop (mpc.h) on the real ANYmal C problem.

#include "legged_nmpc/mpc/mpc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "ocp/locomotion_test_setup.h"

namespace legged_nmpc {
namespace {

using test::AnymalSetup;

std::unique_ptr<Mpc> makeMpc(MpcSettings settings = {}) {
  const AnymalSetup& a = AnymalSetup::get();
  return std::make_unique<Mpc>(a.model, a.legs, a.task, a.gaits, settings);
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

}  // namespace
}  // namespace legged_nmpc
