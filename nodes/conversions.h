#pragma once
/// @file conversions.h
/// Conversions between the ROS-free types of include/legged_nmpc/ and the package's messages
/// (msg/). Header-only, used by the nodes and by test/ros/conversions_gtest.cpp.
///
/// The message types live in the same C++ namespace as the library (catkin generates
/// legged_nmpc::MpcPolicy etc.), which is why their names differ from the library's
/// (Policy, JointTorques).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <legged_nmpc/JointTorqueCommand.h>
#include <legged_nmpc/MpcPolicy.h>

#include "legged_nmpc/mpc/policy.h"
#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {
namespace ros_conversions {

/// Joint names in leg order (LF, RF, LH, RH) × (HAA, HFE, KFE): the order of every 12-vector.
inline std::vector<std::string> jointNames() {
  static const std::array<const char*, 3> kJoints = {"HAA", "HFE", "KFE"};
  std::vector<std::string> names;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (const char* joint : kJoints) names.push_back(std::string(kLegNames[leg]) + "_" + joint);
  }
  return names;
}

/// Fills @p msg (stamp and frame are left to the caller) from @p policy. With
/// @p with_gains false the (N·24·24) gains are not sent (msg->gains empty).
/// Reuses msg's storage: no allocation once the message has been filled at this horizon.
inline void policyToMsg(const Policy& policy, bool with_gains, MpcPolicy* msg) {
  const int n = policy.horizon();
  msg->horizon = static_cast<std::uint32_t>(n);
  msg->state_dim = kStateDim;
  msg->input_dim = kInputDim;
  msg->valid = policy.valid;
  msg->times.assign(policy.times.begin(), policy.times.end());
  msg->states.resize(static_cast<std::size_t>(n + 1) * kStateDim);
  msg->inputs.resize(static_cast<std::size_t>(n) * kInputDim);
  msg->contacts.resize(static_cast<std::size_t>(n));
  for (int k = 0; k <= n; ++k) {
    Eigen::Map<StateVector>(msg->states.data() + k * kStateDim) =
        policy.states[static_cast<std::size_t>(k)];
  }
  for (int k = 0; k < n; ++k) {
    Eigen::Map<InputVector>(msg->inputs.data() + k * kInputDim) =
        policy.inputs[static_cast<std::size_t>(k)];
    msg->contacts[static_cast<std::size_t>(k)] = policy.contacts[static_cast<std::size_t>(k)].bits();
  }
  if (with_gains) {
    constexpr int kGainSize = kInputDim * kStateDim;
    msg->gains.resize(static_cast<std::size_t>(n) * kGainSize);
    using RowMajorGain = Eigen::Matrix<double, kInputDim, kStateDim, Eigen::RowMajor>;
    for (int k = 0; k < n; ++k) {
      Eigen::Map<RowMajorGain>(msg->gains.data() + k * kGainSize) =
          policy.gains[static_cast<std::size_t>(k)];
    }
  } else {
    msg->gains.clear();
  }
}

/// Fills @p policy from @p msg. Returns an empty string on success, otherwise what is wrong
/// (dimensions, sizes, non-increasing times, non-finite numbers); @p policy is then marked
/// invalid. Missing gains are set to zero (the WBC then tracks u* without feedback).
/// Resizes @p policy only when the horizon changes.
inline std::string policyFromMsg(const MpcPolicy& msg, Policy* policy) {
  policy->valid = false;
  const int n = static_cast<int>(msg.horizon);
  if (msg.state_dim != kStateDim || msg.input_dim != kInputDim) {
    return "state_dim/input_dim are " + std::to_string(msg.state_dim) + "/" +
           std::to_string(msg.input_dim) + ", expected " + std::to_string(kStateDim) + "/" +
           std::to_string(kInputDim);
  }
  if (n < 1) return "horizon is 0";
  const auto expect = [](const char* name, std::size_t size, std::size_t expected) {
    return size == expected ? std::string()
                            : std::string(name) + " has " + std::to_string(size) +
                                  " entries, expected " + std::to_string(expected);
  };
  constexpr std::size_t kGainSize = kInputDim * kStateDim;
  std::string error = expect("times", msg.times.size(), n + 1);
  if (error.empty()) error = expect("states", msg.states.size(), (n + 1) * std::size_t{kStateDim});
  if (error.empty()) error = expect("inputs", msg.inputs.size(), n * std::size_t{kInputDim});
  if (error.empty()) error = expect("contacts", msg.contacts.size(), n);
  if (error.empty() && !msg.gains.empty()) error = expect("gains", msg.gains.size(), n * kGainSize);
  if (!error.empty()) return error;
  for (int k = 0; k < n; ++k) {
    if (!(msg.times[k + 1] > msg.times[k])) {
      return "times are not strictly increasing at node " + std::to_string(k + 1);
    }
  }
  const auto finite = [](const std::vector<double>& values) {
    for (double x : values) {
      if (!std::isfinite(x)) return false;
    }
    return true;
  };
  if (!finite(msg.times) || !finite(msg.states) || !finite(msg.inputs) || !finite(msg.gains)) {
    return "the policy has non-finite entries";
  }
  if (policy->horizon() != n) policy->resize(n);
  policy->times.assign(msg.times.begin(), msg.times.end());
  for (int k = 0; k <= n; ++k) {
    policy->states[static_cast<std::size_t>(k)] =
        Eigen::Map<const StateVector>(msg.states.data() + k * kStateDim);
  }
  using RowMajorGain = Eigen::Matrix<double, kInputDim, kStateDim, Eigen::RowMajor>;
  for (int k = 0; k < n; ++k) {
    policy->inputs[static_cast<std::size_t>(k)] =
        Eigen::Map<const InputVector>(msg.inputs.data() + k * kInputDim);
    policy->contacts[static_cast<std::size_t>(k)] = ContactFlags::fromBits(msg.contacts[k]);
    if (msg.gains.empty()) {
      policy->gains[static_cast<std::size_t>(k)].setZero();
    } else {
      policy->gains[static_cast<std::size_t>(k)] =
          Eigen::Map<const RowMajorGain>(msg.gains.data() + k * kGainSize);
    }
  }
  policy->valid = msg.valid;
  return std::string();
}

/// Checks a torque command: 12 finite efforts, and (if names are given) the joint names in
/// order. Returns an empty string if it is usable, otherwise the reason; on success writes the
/// efforts to @p tau.
inline std::string torquesFromMsg(const JointTorqueCommand& msg,
                                  const std::vector<std::string>& joint_names,
                                  Eigen::Matrix<double, kNumJoints, 1>* tau) {
  if (msg.effort.size() != static_cast<std::size_t>(kNumJoints)) {
    return "effort has " + std::to_string(msg.effort.size()) + " entries, expected " +
           std::to_string(kNumJoints);
  }
  if (!msg.name.empty()) {
    if (msg.name.size() != joint_names.size()) {
      return "name has " + std::to_string(msg.name.size()) + " entries, expected " +
             std::to_string(joint_names.size());
    }
    for (std::size_t i = 0; i < joint_names.size(); ++i) {
      if (msg.name[i] != joint_names[i]) {
        return "joint " + std::to_string(i) + " is '" + msg.name[i] + "', expected '" +
               joint_names[i] + "'";
      }
    }
  }
  for (int i = 0; i < kNumJoints; ++i) {
    if (!std::isfinite(msg.effort[static_cast<std::size_t>(i)])) {
      return "effort of " + joint_names[static_cast<std::size_t>(i)] + " is not finite";
    }
  }
  *tau = Eigen::Map<const Eigen::Matrix<double, kNumJoints, 1>>(msg.effort.data());
  return std::string();
}

}  // namespace ros_conversions
}  // namespace legged_nmpc
