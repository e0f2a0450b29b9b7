// Policy <-> MpcPolicy message and torque-command checks (nodes/conversions.h).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "conversions.h"

namespace legged_nmpc {
namespace {

using ros_conversions::policyFromMsg;
using ros_conversions::policyToMsg;
using ros_conversions::torquesFromMsg;

Policy randomPolicy(int horizon, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<int> bits(0, 15);
  Policy policy(horizon);
  for (int k = 0; k <= horizon; ++k) {
    policy.times[k] = 3.0 + 0.015 * k;
    for (int i = 0; i < kStateDim; ++i) policy.states[k](i) = uniform(rng);
  }
  for (int k = 0; k < horizon; ++k) {
    for (int i = 0; i < kInputDim; ++i) policy.inputs[k](i) = uniform(rng);
    for (int r = 0; r < kInputDim; ++r) {
      for (int c = 0; c < kStateDim; ++c) policy.gains[k](r, c) = uniform(rng);
    }
    policy.contacts[k] = ContactFlags::fromBits(static_cast<std::uint8_t>(bits(rng)));
  }
  policy.valid = true;
  return policy;
}

TEST(PolicyConversion, RoundTripIsExact) {
  const Policy policy = randomPolicy(7, 1);
  MpcPolicy msg;
  policyToMsg(policy, true, &msg);
  EXPECT_EQ(msg.horizon, 7u);
  EXPECT_EQ(msg.gains.size(), 7u * 24u * 24u);
  // The documented flattening: gains[(k * input_dim + r) * state_dim + c] = K_k(r, c).
  EXPECT_EQ(msg.gains[(2 * 24 + 5) * 24 + 11], policy.gains[2](5, 11));
  EXPECT_EQ(msg.states[3 * 24 + 9], policy.states[3](9));
  EXPECT_EQ(msg.contacts[4], policy.contacts[4].bits());

  Policy back(2);  // a different horizon: resized by the conversion
  ASSERT_EQ(policyFromMsg(msg, &back), "");
  ASSERT_EQ(back.horizon(), 7);
  EXPECT_TRUE(back.valid);
  for (int k = 0; k <= 7; ++k) {
    EXPECT_EQ(back.times[k], policy.times[k]);
    EXPECT_EQ(back.states[k], policy.states[k]);
  }
  for (int k = 0; k < 7; ++k) {
    EXPECT_EQ(back.inputs[k], policy.inputs[k]);
    EXPECT_EQ(back.gains[k], policy.gains[k]);
    EXPECT_EQ(back.contacts[k], policy.contacts[k]);
  }
  // Evaluating the converted policy gives the same sample.
  PolicySample a, b;
  policy.evaluate(3.04, &a);
  back.evaluate(3.04, &b);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.interval, b.interval);
}

TEST(PolicyConversion, WithoutGainsTheGainsAreZero) {
  const Policy policy = randomPolicy(4, 2);
  MpcPolicy msg;
  policyToMsg(policy, false, &msg);
  EXPECT_TRUE(msg.gains.empty());
  Policy back;
  ASSERT_EQ(policyFromMsg(msg, &back), "");
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(back.gains[k].isZero(0.0));
  EXPECT_EQ(back.inputs[3], policy.inputs[3]);
}

TEST(PolicyConversion, InconsistentMessagesAreRejectedAndLeaveThePolicyInvalid) {
  const Policy policy = randomPolicy(5, 3);
  MpcPolicy good;
  policyToMsg(policy, true, &good);
  Policy out;

  MpcPolicy msg = good;
  msg.states.pop_back();
  EXPECT_NE(policyFromMsg(msg, &out).find("states has"), std::string::npos);
  EXPECT_FALSE(out.valid);

  msg = good;
  msg.state_dim = 23;
  EXPECT_NE(policyFromMsg(msg, &out).find("state_dim"), std::string::npos);

  msg = good;
  msg.times[3] = msg.times[2];
  EXPECT_NE(policyFromMsg(msg, &out).find("strictly increasing"), std::string::npos);

  msg = good;
  msg.inputs[10] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(policyFromMsg(msg, &out).find("non-finite"), std::string::npos);
  EXPECT_FALSE(out.valid);

  msg = good;
  msg.gains.resize(10);
  EXPECT_NE(policyFromMsg(msg, &out).find("gains has"), std::string::npos);

  msg = good;
  msg.horizon = 0;
  EXPECT_NE(policyFromMsg(msg, &out), "");

  ASSERT_EQ(policyFromMsg(good, &out), "");
  EXPECT_TRUE(out.valid);
}

TEST(TorqueConversion, AcceptsTwelveFiniteEffortsInJointOrder) {
  const std::vector<std::string> names = ros_conversions::jointNames();
  ASSERT_EQ(names.size(), 12u);
  EXPECT_EQ(names[0], "LF_HAA");
  EXPECT_EQ(names[5], "RF_KFE");
  EXPECT_EQ(names[11], "RH_KFE");

  JointTorqueCommand msg;
  msg.name = names;
  for (int i = 0; i < 12; ++i) msg.effort.push_back(0.5 * i - 2.0);
  Eigen::Matrix<double, 12, 1> tau;
  ASSERT_EQ(torquesFromMsg(msg, names, &tau), "");
  EXPECT_EQ(tau(7), 0.5 * 7 - 2.0);

  msg.name.clear();  // names are optional
  EXPECT_EQ(torquesFromMsg(msg, names, &tau), "");

  JointTorqueCommand bad = msg;
  bad.effort.pop_back();
  EXPECT_NE(torquesFromMsg(bad, names, &tau).find("11 entries"), std::string::npos);
  bad = msg;
  bad.effort[4] = std::numeric_limits<double>::infinity();
  EXPECT_NE(torquesFromMsg(bad, names, &tau).find("RF_HFE"), std::string::npos);
  bad = msg;
  bad.name = names;
  std::swap(bad.name[0], bad.name[1]);
  EXPECT_NE(torquesFromMsg(bad, names, &tau).find("LF_HFE"), std::string::npos);
}

}  // namespace
}  // namespace legged_nmpc
