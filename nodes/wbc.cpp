/// @file wbc.cpp
/// ROS node `wbc`: a thin shell around legged_nmpc::WholeBodyController. Answers every
/// robot_state (1 kHz sim time) with joint_torques computed from the latest valid policy
/// (mpc_policy); when the policy is older than its validity window (wbc.yaml) the controller
/// goes to its safe stance/damping mode, and the node says so (a warning and /diagnostics).
///
/// Pacing (~pacing), the same as the simulator's:
///  * realtime: a received policy is used from its arrival on (the latency is real).
///  * lockstep: the closed loop of the scenario runner (runner/closed_loop.h) is reproduced
///    exactly: the MPC solves at every tick (round(1 / (rate dt)) steps) from the state of that
///    tick, and the policy of tick p is used from step p + latency (mpc.yaml's latency_ms; the
///    very first policy at once). The node waits for that policy before it answers the state
///    (so the simulator waits too), unless the mpc node is gone (no publisher on mpc_policy) or
///    ~policy_wait_timeout wall seconds passed: then it answers with what it has, and the
///    controller's own staleness rules apply (this is what the "mpc killed" rostest checks).
///
/// Publishes: joint_torques (legged_nmpc/JointTorqueCommand, stamped with the state's time),
/// /diagnostics (diagnostic_msgs, name "wbc": status, safe_mode, safe_mode_since, calls).
/// Parameters (private): pacing (realtime), robot_yaml, wbc_yaml, mpc_yaml (defaults in
/// config/anymal_c/ of the package), policy_wait_timeout (5 s wall), first_policy_timeout
/// (120 s wall: the MPC's first solve and start-up), diagnostics_period (0.1 s sim time).

#include <ros/ros.h>

#include <diagnostic_msgs/DiagnosticArray.h>

#include <legged_nmpc/JointTorqueCommand.h>
#include <legged_nmpc/MpcPolicy.h>
#include <legged_nmpc/RobotState.h>

#include <Eigen/Core>
#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "conversions.h"
#include "node_main.h"
#include "legged_nmpc/control/wbc_settings.h"
#include "legged_nmpc/control/whole_body_controller.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/mpc/mpc_settings.h"
#include "legged_nmpc/mpc/policy.h"

namespace legged_nmpc {
namespace {

constexpr double kDt = 0.001;  // the simulator's step (checked against robot_state stamps)

long stepOf(const ros::Time& t) { return std::lround(t.toSec() / kDt); }

diagnostic_msgs::KeyValue keyValue(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  return kv;
}

class WbcNode {
 public:
  WbcNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    const std::string config = std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/";
    const std::string pacing = pnh.param<std::string>("pacing", "realtime");
    if (pacing != "realtime" && pacing != "lockstep") {
      throw std::invalid_argument("~pacing is '" + pacing + "', expected realtime or lockstep");
    }
    lockstep_ = pacing == "lockstep";
    legs_ = loadLegFrames(pnh.param<std::string>("robot_yaml", config + "robot.yaml"));
    const WbcSettings wbc_settings =
        loadWbcSettings(pnh.param<std::string>("wbc_yaml", config + "wbc.yaml"));
    const MpcSettings mpc_settings =
        loadMpcSettings(pnh.param<std::string>("mpc_yaml", config + "mpc.yaml"));
    mpc_period_ = std::max<long>(1, std::lround(1.0 / (mpc_settings.rate_hz * kDt)));
    latency_steps_ = std::llround(mpc_settings.latency_ms * 1e-3 / kDt);
    policy_wait_timeout_ = pnh.param("policy_wait_timeout", 5.0);
    first_policy_timeout_ = pnh.param("first_policy_timeout", 120.0);
    diagnostics_period_ = pnh.param("diagnostics_period", 0.1);
    model_ = std::make_unique<RobotModel>(loadRobotModel(legs_));
    wbc_ = std::make_unique<WholeBodyController>(*model_, legs_, wbc_settings);
    q_ = Eigen::VectorXd::Zero(model_->nq());
    v_ = Eigen::VectorXd::Zero(model_->nv());
    // Lockstep: the policies in flight are the ones released within the latency, one per MPC
    // period (+ the one being received); a fixed 8 dropped due ones at latencies >= 8 periods.
    queue_.resize(static_cast<std::size_t>(latency_steps_ / mpc_period_ + 3));
    for (Slot& slot : queue_) slot.policy.resize(1);

    cmd_.name = ros_conversions::jointNames();
    cmd_.effort.resize(kNumJoints);
    torque_pub_ = nh.advertise<JointTorqueCommand>("joint_torques", 10);
    diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
    policy_sub_ = nh.subscribe("mpc_policy", 10, &WbcNode::onPolicy, this,
                               ros::TransportHints().tcpNoDelay());
    state_sub_ = nh.subscribe("robot_state", 10, &WbcNode::onState, this,
                              ros::TransportHints().tcpNoDelay());
    wait_timer_ = nh.createWallTimer(ros::WallDuration(0.05), &WbcNode::onWaitTimer, this);
    ROS_INFO("wbc: %s pacing, MPC every %ld steps, latency %ld steps", pacing.c_str(),
             mpc_period_, latency_steps_);
  }

 private:
  // A received policy and the step from which it may be used.
  struct Slot {
    Policy policy;
    long release_step = 0;
  };

  void onPolicy(const MpcPolicy::ConstPtr& msg) {
    if (queue_size_ == static_cast<int>(queue_.size())) {
      // Should not happen (the queue covers the latency): drop the oldest.
      queue_head_ = (queue_head_ + 1) % static_cast<int>(queue_.size());
      --queue_size_;
    }
    Slot& slot = queue_[static_cast<std::size_t>(queue_head_ + queue_size_) % queue_.size()];
    const std::string error = ros_conversions::policyFromMsg(*msg, &slot.policy);
    if (!error.empty()) {
      ROS_ERROR_THROTTLE(1.0, "wbc: policy rejected: %s", error.c_str());
      return;
    }
    const long tick = stepOf(msg->header.stamp);
    last_policy_tick_ = tick;
    mpc_seen_ = true;
    if (!lockstep_) {
      active_ = slot.policy;
      have_active_ = true;
    } else {
      slot.release_step = received_first_ ? tick + latency_steps_ : tick;
      ++queue_size_;
    }
    received_first_ = true;
    if (pending_state_) processState(*pending_state_);
  }

  void onState(const RobotState::ConstPtr& msg) {
    if (last_state_stamp_ == msg->header.stamp && answered_last_) {
      // The simulator republished the state it waits on: answer again (ours may be lost).
      torque_pub_.publish(cmd_);
      return;
    }
    if (!pending_state_ || pending_state_->header.stamp != msg->header.stamp) {
      pending_since_ = ros::WallTime::now();  // a republish does not restart the wait
    }
    pending_state_ = msg;
    processState(*msg);
  }

  void onWaitTimer(const ros::WallTimerEvent&) {
    if (pending_state_) processState(*pending_state_);
  }

  // The policy tick the state at @p step needs in lockstep (the newest tick p whose release
  // p + latency has come; tick 0's policy is used at once).
  long requiredTick(long step) const {
    long p = (step / mpc_period_) * mpc_period_;
    while (p > first_tick_ && p + latency_steps_ > step) p -= mpc_period_;
    return p;
  }

  void processState(const RobotState& s) {
    const long step = stepOf(s.header.stamp);
    if (lockstep_) {
      if (!first_tick_known_) {
        first_tick_ = (step / mpc_period_) * mpc_period_;
        first_tick_known_ = true;
      }
      const bool mpc_alive = policy_sub_.getNumPublishers() > 0;
      const long required = requiredTick(step);
      const bool have_needed = received_first_ && last_policy_tick_ >= required;
      if (!have_needed && (mpc_alive || !mpc_seen_) && required != gave_up_tick_) {
        const double waited = (ros::WallTime::now() - pending_since_).toSec();
        const double limit = received_first_ ? policy_wait_timeout_ : first_policy_timeout_;
        if (waited < limit) return;  // wait for the MPC (the simulator waits for us)
        // Give up on this tick only: the states until the next tick go on without waiting.
        gave_up_tick_ = required;
        ROS_WARN("wbc: no policy for the tick at %.3f s after %.1f s wall: going on without it",
                 required * kDt, waited);
      }
      // Activate the newest queued policy whose release has come.
      while (queue_size_ > 0 && queue_[static_cast<std::size_t>(queue_head_)].release_step <= step) {
        active_ = queue_[static_cast<std::size_t>(queue_head_)].policy;
        have_active_ = true;
        queue_head_ = (queue_head_ + 1) % static_cast<int>(queue_.size());
        --queue_size_;
      }
    }
    pending_state_.reset();

    for (int i = 0; i < 18; ++i) {
      q_(i) = s.q[i];
      v_(i) = s.v[i];
    }
    ContactFlags measured = ContactFlags::fly();
    for (int leg = 0; leg < kNumLegs; ++leg) measured.setContact(leg, s.foot_contact[leg]);
    const double t = s.header.stamp.toSec();
    WbcStatus status = WbcStatus::kPolicyInvalid;
    try {
      status = wbc_->compute(active_, t, q_, v_, measured, &tau_);
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(1.0, "wbc: %s", e.what());
      tau_.setZero();
    }
    cmd_.header.stamp = s.header.stamp;
    for (int i = 0; i < kNumJoints; ++i) cmd_.effort[i] = tau_(i);
    torque_pub_.publish(cmd_);
    last_state_stamp_ = s.header.stamp;
    answered_last_ = true;

    const bool safe = isSafeMode(status);
    if (safe && !was_safe_) {
      safe_since_ = t;
      if (have_active_) {
        ROS_WARN("wbc: safe mode at t = %.3f s (%s)", t, to_string(status));
      } else {
        ROS_INFO("wbc: holding the standing posture until the first policy (%s)",
                 to_string(status));
      }
    } else if (!safe && was_safe_) {
      ROS_INFO("wbc: tracking the policy again at t = %.3f s", t);
    }
    was_safe_ = safe;
    last_status_ = status;
    if (t >= next_diagnostics_) {
      publishDiagnostics(s.header.stamp);
      next_diagnostics_ = t + diagnostics_period_;
    }
  }

  void publishDiagnostics(const ros::Time& stamp) {
    diagnostic_msgs::DiagnosticArray array;
    array.header.stamp = stamp;
    diagnostic_msgs::DiagnosticStatus st;
    st.name = "wbc";
    st.hardware_id = "legged_nmpc";
    st.level = was_safe_ ? diagnostic_msgs::DiagnosticStatus::WARN
                         : diagnostic_msgs::DiagnosticStatus::OK;
    st.message = was_safe_ ? std::string("safe mode: ") + to_string(last_status_) : "tracking";
    st.values.push_back(keyValue("status", to_string(last_status_)));
    st.values.push_back(keyValue("safe_mode", was_safe_ ? "true" : "false"));
    st.values.push_back(keyValue("safe_mode_since", was_safe_ ? std::to_string(safe_since_) : ""));
    st.values.push_back(keyValue("calls", std::to_string(wbc_->info().calls)));
    st.values.push_back(keyValue("safe_mode_calls", std::to_string(wbc_->info().safe_mode_calls)));
    st.values.push_back(keyValue("saturation_fraction",
                                 std::to_string(wbc_->info().saturationFraction())));
    array.status.push_back(st);
    diag_pub_.publish(array);
  }

  bool lockstep_ = false;
  LegFrames legs_;
  std::unique_ptr<RobotModel> model_;
  std::unique_ptr<WholeBodyController> wbc_;
  long mpc_period_ = 10;
  long latency_steps_ = 10;
  double policy_wait_timeout_ = 5.0;
  double first_policy_timeout_ = 120.0;
  double diagnostics_period_ = 0.1;
  double next_diagnostics_ = 0.0;

  std::vector<Slot> queue_;  // ring buffer, sized in the constructor
  int queue_head_ = 0;
  int queue_size_ = 0;
  Policy active_;
  bool have_active_ = false;
  bool received_first_ = false;
  bool mpc_seen_ = false;
  long last_policy_tick_ = -1;
  long gave_up_tick_ = -1;
  long first_tick_ = 0;
  bool first_tick_known_ = false;

  RobotState::ConstPtr pending_state_;
  ros::WallTime pending_since_;
  ros::Time last_state_stamp_;
  bool answered_last_ = false;
  Eigen::VectorXd q_, v_;
  JointTorques tau_ = JointTorques::Zero();
  JointTorqueCommand cmd_;
  bool was_safe_ = false;
  double safe_since_ = 0.0;
  WbcStatus last_status_ = WbcStatus::kPolicyInvalid;

  ros::Publisher torque_pub_, diag_pub_;
  ros::Subscriber policy_sub_, state_sub_;
  ros::WallTimer wait_timer_;
};

}  // namespace
}  // namespace legged_nmpc

int main(int argc, char** argv) {
  return legged_nmpc::runNode<legged_nmpc::WbcNode>(argc, argv, "wbc");
}
