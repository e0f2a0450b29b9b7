/// @file wbc_node.cpp
/// ROS node `wbc`: a thin shell around legged_nmpc::StateEstimator and
/// legged_nmpc::WholeBodyController, the robot's 1 kHz loop. On every sensor sample (`sensors`,
/// legged_nmpc/SensorData from mujoco_sim, 1 kHz sim time), as runner/closed_loop.h does:
///   1. the state estimator (estimation/state_estimator.h) updates on the IMU, the joint
///      encoders and the drive torques, with the contacts of the policy the WBC tracks at that
///      time as the contact detector's prior;
///   2. the estimate goes out as `robot_state` (legged_nmpc/RobotState: q, v, foot_contact = the
///      DETECTED contacts; non_foot_contacts 0, a robot cannot sense it), the state the mpc node
///      solves on;
///   3. the WBC answers with joint_torques computed from the latest valid policy (mpc_policy)
///      and the estimate. An unusable estimate (estimateUsable() false: not initialised,
///      diverged) gives the WBC an invalid policy, i.e. its safe mode. When the policy is older
///      than its validity window (wbc.yaml) the controller goes to its safe stance/damping mode,
///      and the node says so (a warning and /diagnostics).
/// Why in this node and not a node of its own: the WBC needs the estimate of the very sample it
/// answers, with no extra hop; in the lockstep chain a fourth node would add one more message
/// and context switch per millisecond (on a 2-core machine that is what limits the real-time
/// factor).
///
/// Initialisation (honestly: the one thing taken from the simulator's truth): the estimator is
/// reset at the first sample from the ground-truth pose and velocity of that sample's time (the
/// `ground_truth` message with the same stamp; the node waits for it). Its world frame is then
/// the odometry frame defined by the start pose, as closed_loop.h does; after that the truth is
/// not read (the subscription is closed). A simulator ~reset (SensorData::sim_resets changes)
/// puts the robot somewhere no sensor sees: the estimator is re-initialised the same way.
/// With ~estimator:=ground_truth (comparisons only) the node reads `ground_truth` instead of
/// `sensors` and republishes it unchanged as robot_state (true contacts).
///
/// Pacing (~pacing), the same as the simulator's:
///  * realtime: a received policy is used from its arrival on (the latency is real).
///  * lockstep: the closed loop of the scenario runner (runner/closed_loop.h) is reproduced
///    exactly: the MPC solves at every tick (round(1 / (rate dt)) steps) from the state of that
///    tick, and the policy of tick p is used from step p + latency (mpc.yaml's latency_ms; the
///    very first policy at once). The node waits for that policy before it answers the sample
///    (so the simulator waits too), unless the mpc node is gone (no publisher on mpc_policy) or
///    ~policy_wait_timeout wall seconds passed: then it answers with what it has, and the
///    controller's own staleness rules apply (this is what the "mpc killed" rostest checks).
///    The estimator's planned contacts come from the policy active at the sample's step, so
///    the node first waits for the policies released by then (they never depend on this
///    sample), updates the estimator once, publishes robot_state, then (at a tick with no
///    latency) waits for the policy of this very state.
///
/// Publishes: joint_torques (legged_nmpc/JointTorqueCommand, stamped with the sample's time),
/// robot_state (every sample), at ~publish_rate: estimated_odom (nav_msgs/Odometry of the
/// estimate, world -> base, with the estimate's pose and linear-twist covariance) and the tf
/// world -> base of the estimate; /diagnostics (diagnostic_msgs) "wbc" (status, safe_mode,
/// safe_mode_since, calls) and "state_estimator" (estimator, status, updates, rejected samples
/// by reason, contacts, velocity standard deviation).
/// Parameters (private): pacing (realtime), estimator (invariant_ekf | linear_kf |
/// ground_truth; "" = estimator.yaml's `estimator`), estimator_yaml, robot_yaml, wbc_yaml,
/// mpc_yaml (defaults in config/anymal_c/ of the package), policy_wait_timeout (5 s wall),
/// first_policy_timeout (120 s wall: the MPC's first solve and start-up), diagnostics_period
/// (0.1 s sim time), publish_rate (100 Hz sim time, estimated_odom and tf).

#include <ros/ros.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <tf2_ros/transform_broadcaster.h>

#include <legged_nmpc/JointTorqueCommand.h>
#include <legged_nmpc/MpcPolicy.h>
#include <legged_nmpc/RobotState.h>
#include <legged_nmpc/SensorData.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "conversions.h"
#include "diagnostics.h"
#include "node_main.h"
#include "legged_nmpc/control/wbc_settings.h"
#include "legged_nmpc/control/whole_body_controller.h"
#include "legged_nmpc/estimation/state_estimator.h"
#include "legged_nmpc/model/euler_zyx.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/mpc/mpc_settings.h"
#include "legged_nmpc/mpc/policy.h"
#include "legged_nmpc/sim/sim_settings.h"

namespace legged_nmpc {
namespace {

constexpr double kDt = kControlTimestep;  // the simulator's step (sample stamps are multiples)

long stepOf(const ros::Time& t) { return std::lround(t.toSec() / kDt); }


class WbcNode {
 public:
  WbcNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh) {
    const std::string config = std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/";
    lockstep_ = lockstepPacing(pnh);
    legs_ = loadLegFrames(pnh.param<std::string>("robot_yaml", config + "robot.yaml"));
    const WbcSettings wbc_settings =
        loadWbcSettings(pnh.param<std::string>("wbc_yaml", config + "wbc.yaml"));
    const MpcSettings mpc_settings =
        loadMpcSettings(pnh.param<std::string>("mpc_yaml", config + "mpc.yaml"));
    const std::string estimator_yaml =
        pnh.param<std::string>("estimator_yaml", config + "estimator.yaml");
    EstimatorSettings estimator_settings = loadEstimatorSettings(estimator_yaml);
    const std::string estimator_name = pnh.param<std::string>("estimator", "");
    if (!estimator_name.empty()) {
      try {
        estimator_settings.kind = estimatorKindFromString(estimator_name);
      } catch (const std::exception& e) {
        throw std::invalid_argument("~estimator: " + std::string(e.what()));
      }
    }
    kind_ = estimator_settings.kind;
    mpc_period_ = mpc_settings.periodSteps(kDt);
    latency_steps_ = std::llround(mpc_settings.latency_ms * 1e-3 / kDt);
    policy_wait_timeout_ = pnh.param("policy_wait_timeout", 5.0);
    first_policy_timeout_ = pnh.param("first_policy_timeout", 120.0);
    diagnostics_period_ = pnh.param("diagnostics_period", 0.1);
    const double publish_rate = pnh.param("publish_rate", 100.0);
    if (!(publish_rate > 0.0) || !std::isfinite(publish_rate)) {
      throw std::invalid_argument("~publish_rate must be > 0 Hz, got " +
                                  std::to_string(publish_rate));
    }
    publish_every_ = static_cast<long>(std::clamp(std::round(1.0 / (publish_rate * kDt)), 1.0, 1e9));
    model_ = std::make_unique<RobotModel>(loadRobotModel(legs_));
    wbc_ = std::make_unique<WholeBodyController>(*model_, legs_, wbc_settings);
    if (kind_ != EstimatorKind::kGroundTruth) {
      estimator_ = std::make_unique<StateEstimator>(*model_, estimator_settings);
    }
    q_ = Eigen::VectorXd::Zero(model_->nq());
    v_ = Eigen::VectorXd::Zero(model_->nv());
    // Lockstep: the policies in flight are the ones released within the latency, one per MPC
    // period (+ the one being received); a fixed 8 dropped due ones at latencies >= 8 periods.
    queue_.resize(static_cast<std::size_t>(latency_steps_ / mpc_period_ + 3));
    for (Slot& slot : queue_) slot.policy.resize(1);

    cmd_.name = ros_conversions::jointNames();
    cmd_.effort.resize(kNumJoints);
    state_msg_.header.frame_id = "world";
    torque_pub_ = nh.advertise<JointTorqueCommand>("joint_torques", 10);
    state_pub_ = nh.advertise<RobotState>("robot_state", 10);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("estimated_odom", 10);
    diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
    policy_sub_ = nh.subscribe("mpc_policy", 10, &WbcNode::onPolicy, this,
                               ros::TransportHints().tcpNoDelay());
    if (estimator_) {
      sensors_sub_ = nh.subscribe("sensors", 10, &WbcNode::onSensors, this,
                                  ros::TransportHints().tcpNoDelay());
      subscribeTruth();  // for the initialisation only
    } else {
      truth_sub_ = nh.subscribe("ground_truth", 10, &WbcNode::onTruthSample, this,
                                ros::TransportHints().tcpNoDelay());
    }
    wait_timer_ = nh.createWallTimer(ros::WallDuration(0.05), &WbcNode::onWaitTimer, this);
    ROS_INFO("wbc: %s pacing, MPC every %ld steps, latency %ld steps, estimator %s",
             lockstep_ ? "lockstep" : "realtime", mpc_period_, latency_steps_, to_string(kind_));
  }

 private:
  // A received policy and the step from which it may be used.
  struct Slot {
    Policy policy;
    long release_step = 0;
  };

  void subscribeTruth() {
    truth_sub_ = nh_.subscribe("ground_truth", 10, &WbcNode::onTruthForInit, this,
                               ros::TransportHints().tcpNoDelay());
  }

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
    if (pending_) processPending();
  }

  void onSensors(const SensorData::ConstPtr& msg) {
    if (!acceptSample(msg->header.stamp)) return;
    pending_sensors_ = msg;
    processPending();
  }

  // ~estimator:=ground_truth: the truth is the sample.
  void onTruthSample(const RobotState::ConstPtr& msg) {
    if (!acceptSample(msg->header.stamp)) return;
    pending_truth_ = msg;
    processPending();
  }

  // The estimator's (re-)initialisation waits for the truth of the sample's time.
  void onTruthForInit(const RobotState::ConstPtr& msg) {
    init_truth_ = msg;
    if (pending_) processPending();
  }

  // Bookkeeping of a new sample stamped @p stamp; false if it needs no processing (an answered
  // republish is answered again here, an older sample is ignored).
  bool acceptSample(const ros::Time& stamp) {
    if (answered_last_ && stamp == last_state_stamp_) {
      // The simulator republished the sample it waits on: answer again (ours may be lost).
      torque_pub_.publish(cmd_);
      return false;
    }
    if (answered_last_ && stamp < last_state_stamp_) return false;
    if (pending_ && pending_stamp_ == stamp) {
      // A republish of the sample we wait on: the estimate of it again (for an mpc that
      // subscribed late); the wait goes on.
      if (estimated_) state_pub_.publish(state_msg_);
      return false;
    }
    pending_ = true;
    pending_stamp_ = stamp;
    pending_since_ = ros::WallTime::now();
    estimated_ = false;
    return true;
  }

  void onWaitTimer(const ros::WallTimerEvent&) {
    if (pending_) processPending();
  }

  // The policy tick the state at @p step needs in lockstep (the newest tick p whose release
  // p + latency has come; tick 0's policy is used at once).
  long requiredTick(long step) const {
    long p = (step / mpc_period_) * mpc_period_;
    while (p > first_tick_ && p + latency_steps_ > step) p -= mpc_period_;
    return p;
  }

  // Lockstep: true once the policy of tick @p required has arrived, or waiting for it is over
  // (the mpc is gone, or the wall-time limit passed: then this tick is given up).
  bool policyReady(long required) {
    const bool mpc_alive = policy_sub_.getNumPublishers() > 0;
    const bool have_needed = received_first_ && last_policy_tick_ >= required;
    if (have_needed || !(mpc_alive || !mpc_seen_) || required == gave_up_tick_) return true;
    const double waited = (ros::WallTime::now() - pending_since_).toSec();
    const double limit = received_first_ ? policy_wait_timeout_ : first_policy_timeout_;
    if (waited < limit) return false;  // wait for the MPC (the simulator waits for us)
    // Give up on this tick only: the states until the next tick go on without waiting.
    gave_up_tick_ = required;
    ROS_WARN("wbc: no policy for the tick at %.3f s after %.1f s wall: going on without it",
             required * kDt, waited);
    return true;
  }

  // Lockstep: activates the newest queued policy whose release has come.
  void activateReleased(long step) {
    while (queue_size_ > 0 && queue_[static_cast<std::size_t>(queue_head_)].release_step <= step) {
      active_ = queue_[static_cast<std::size_t>(queue_head_)].policy;
      have_active_ = true;
      queue_head_ = (queue_head_ + 1) % static_cast<int>(queue_.size());
      --queue_size_;
    }
  }

  void processPending() {
    const long step = stepOf(pending_stamp_);
    if (lockstep_ && !first_tick_known_) {
      first_tick_ = (step / mpc_period_) * mpc_period_;
      first_tick_known_ = true;
    }
    if (!estimated_) {
      if (lockstep_) {
        // The policies released by this step never depend on this sample: wait for them, so
        // that the estimator's planned contacts are those of the policy the WBC will track.
        const long required = requiredTick(step);
        if (required < step && !policyReady(required)) return;
        activateReleased(step);
      }
      if (!estimate()) return;  // waiting for the truth of the initialisation
      estimated_ = true;
    }
    if (lockstep_) {
      if (!policyReady(requiredTick(step))) return;
      activateReleased(step);
    }
    pending_ = false;
    pending_sensors_.reset();
    pending_truth_.reset();
    answer();
  }

  // Step 1-2 of the file comment: q_, v_, measured_ and estimate_ok_ of the pending sample, and
  // robot_state. False while the estimator waits for the truth to initialise from.
  bool estimate() {
    const ros::Time stamp = pending_stamp_;
    const double t = stamp.toSec();
    if (!estimator_) {
      const RobotState& s = *pending_truth_;
      for (int i = 0; i < 18; ++i) {
        q_(i) = s.q[i];
        v_(i) = s.v[i];
      }
      measured_ = ContactFlags::fly();
      for (int leg = 0; leg < kNumLegs; ++leg) measured_.setContact(leg, s.foot_contact[leg]);
      estimate_ok_ = true;
      ++updates_;
      state_msg_ = s;
      state_pub_.publish(state_msg_);
      return true;
    }
    const SensorData& s = *pending_sensors_;
    if (!initialized_ || s.sim_resets != sim_resets_) {
      if (!init_truth_ || init_truth_->header.stamp != stamp) {
        if (!truth_sub_) subscribeTruth();
        return false;
      }
      const RobotState& truth = *init_truth_;
      const Eigen::Vector3d theta(truth.q[3], truth.q[4], truth.q[5]);
      // The first sample then propagates over one step from there (closed_loop.h does the same).
      estimator_->reset(t - kDt, rotationMatrixZyx<double>(theta),
                        Eigen::Vector3d(truth.q[0], truth.q[1], truth.q[2]),
                        Eigen::Vector3d(truth.v[0], truth.v[1], truth.v[2]));
      if (initialized_) {
        ROS_INFO("wbc: the simulator was reset: estimator re-initialised at t = %.3f s", t);
      } else {
        ROS_INFO("wbc: %s estimator initialised at t = %.3f s from the start pose (the "
                 "odometry frame)", to_string(kind_), t);
      }
      initialized_ = true;
      sim_resets_ = s.sim_resets;
      truth_sub_.shutdown();
      truth_sub_ = ros::Subscriber();
      init_truth_.reset();
    }
    sample_.t = t;
    sample_.imu_valid = s.imu_new;
    sample_.gyro_B = Eigen::Vector3d(s.gyro.x, s.gyro.y, s.gyro.z);
    sample_.accel_B = Eigen::Vector3d(s.accel.x, s.accel.y, s.accel.z);
    sample_.encoders_valid = true;
    for (int i = 0; i < kNumJoints; ++i) {
      sample_.q_joints(i) = s.q_joints[i];
      sample_.v_joints(i) = s.v_joints[i];
      sample_.tau_joints(i) = s.tau_joints[i];
    }
    // The prior of the contact detector: the plan the WBC is tracking, at t.
    ContactFlags planned = ContactFlags::stance();
    if (active_.valid) planned = active_.contacts[static_cast<std::size_t>(active_.intervalAt(t))];
    const EstimatorStatus status = estimator_->update(sample_, planned);
    last_estimator_status_ = status;
    if (status == EstimatorStatus::kRejectedNonFinite) ++rejected_non_finite_;
    if (status == EstimatorStatus::kRejectedOutOfOrder) ++rejected_out_of_order_;
    if (status == EstimatorStatus::kDiverged) ++diverged_;
    estimate_ok_ = estimateUsable(status);
    if (!estimate_ok_) {
      ++unusable_;
      ROS_ERROR_THROTTLE(1.0, "wbc: state estimate unusable (%s) at t = %.3f s: safe mode",
                         to_string(status), t);
    }
    ++updates_;
    const StateEstimate& e = estimator_->estimate();
    q_ = e.q;
    v_ = e.v;
    measured_ = e.contacts;

    state_msg_.header.stamp = stamp;
    for (int i = 0; i < 18; ++i) {
      state_msg_.q[i] = e.q(i);
      state_msg_.v[i] = e.v(i);
    }
    for (int i = 0; i < kNumJoints; ++i) state_msg_.tau[i] = s.tau_joints[i];
    state_msg_.torque_source = s.torque_source;
    for (int leg = 0; leg < kNumLegs; ++leg) state_msg_.foot_contact[leg] = e.contacts.inContact(leg);
    state_msg_.non_foot_contacts = 0;  // no sensor for it
    state_pub_.publish(state_msg_);
    if (stepOf(stamp) % publish_every_ == 0) publishOdometry(stamp, e);
    return true;
  }

  // estimated_odom and the tf world -> base of the estimate @p e.
  void publishOdometry(const ros::Time& stamp, const StateEstimate& e) {
    nav_msgs::Odometry odom;
    odom.header.stamp = stamp;
    odom.header.frame_id = "world";
    odom.child_frame_id = "base";
    odom.pose.pose.position.x = e.q(0);
    odom.pose.pose.position.y = e.q(1);
    odom.pose.pose.position.z = e.q(2);
    odom.pose.pose.orientation.w = e.quat_WB.w();
    odom.pose.pose.orientation.x = e.quat_WB.x();
    odom.pose.pose.orientation.y = e.quat_WB.y();
    odom.pose.pose.orientation.z = e.quat_WB.z();
    // nav_msgs/Odometry: pose covariance of (x, y, z, rotation about the world's X, Y, Z), in
    // the header frame; the estimate's covariance is of [rotation vector (world), v_WB, p_WB].
    const Eigen::Matrix<double, 9, 9>& P = e.covariance;
    Eigen::Matrix<double, 6, 6> pose_cov;
    pose_cov << P.block<3, 3>(6, 6), P.block<3, 3>(6, 0), P.block<3, 3>(0, 6), P.block<3, 3>(0, 0);
    Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(odom.pose.covariance.data()) = pose_cov;
    // The twist is in the child frame (base): v_B = R_WB^T v_WB, so its covariance is
    // R^T P_vv R. The angular velocity is the bias-corrected gyro: no covariance is estimated
    // for it (left 0).
    const Eigen::Matrix3d R = e.quat_WB.toRotationMatrix();
    const Eigen::Vector3d v_B = R.transpose() * e.v.head<3>();
    const Eigen::Vector3d omega_B = R.transpose() * e.v.segment<3>(3);
    odom.twist.twist.linear.x = v_B.x();
    odom.twist.twist.linear.y = v_B.y();
    odom.twist.twist.linear.z = v_B.z();
    odom.twist.twist.angular.x = omega_B.x();
    odom.twist.twist.angular.y = omega_B.y();
    odom.twist.twist.angular.z = omega_B.z();
    Eigen::Matrix<double, 6, 6> twist_cov = Eigen::Matrix<double, 6, 6>::Zero();
    twist_cov.topLeftCorner<3, 3>() = R.transpose() * P.block<3, 3>(3, 3) * R;
    Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(odom.twist.covariance.data()) =
        twist_cov;
    odom_pub_.publish(odom);

    geometry_msgs::TransformStamped tf;
    tf.header = odom.header;
    tf.child_frame_id = "base";
    tf.transform.translation.x = e.q(0);
    tf.transform.translation.y = e.q(1);
    tf.transform.translation.z = e.q(2);
    tf.transform.rotation = odom.pose.pose.orientation;
    tf_broadcaster_.sendTransform(tf);
  }

  // Step 3: the torques of the pending sample (its estimate is in q_, v_, measured_).
  void answer() {
    const ros::Time stamp = pending_stamp_;
    const double t = stamp.toSec();
    WbcStatus status = WbcStatus::kPolicyInvalid;
    try {
      // An unusable estimate: safe mode, as for a policy the WBC cannot use.
      status = wbc_->compute(estimate_ok_ ? active_ : no_policy_, t, q_, v_, measured_, &tau_);
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(1.0, "wbc: %s", e.what());
      tau_.setZero();
    }
    cmd_.header.stamp = stamp;
    for (int i = 0; i < kNumJoints; ++i) cmd_.effort[i] = tau_(i);
    torque_pub_.publish(cmd_);
    last_state_stamp_ = stamp;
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
      publishDiagnostics(stamp);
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
    array.status.push_back(estimatorDiagnostics());
    diag_pub_.publish(array);
  }

  diagnostic_msgs::DiagnosticStatus estimatorDiagnostics() const {
    diagnostic_msgs::DiagnosticStatus st;
    st.name = "state_estimator";
    st.hardware_id = "legged_nmpc";
    const EstimatorStatus status =
        estimator_ ? last_estimator_status_ : EstimatorStatus::kOk;  // the truth is always "ok"
    st.level = !estimateUsable(status) ? diagnostic_msgs::DiagnosticStatus::ERROR
               : status != EstimatorStatus::kOk ? diagnostic_msgs::DiagnosticStatus::WARN
                                                : diagnostic_msgs::DiagnosticStatus::OK;
    st.message = std::string(to_string(kind_)) + ": " + to_string(status);
    st.values.push_back(keyValue("estimator", to_string(kind_)));
    st.values.push_back(keyValue("status", to_string(status)));
    st.values.push_back(keyValue("updates", std::to_string(updates_)));
    st.values.push_back(keyValue("rejected", std::to_string(rejected_non_finite_ +
                                                            rejected_out_of_order_)));
    st.values.push_back(keyValue("rejected_non_finite", std::to_string(rejected_non_finite_)));
    st.values.push_back(keyValue("rejected_out_of_order", std::to_string(rejected_out_of_order_)));
    st.values.push_back(keyValue("diverged_samples", std::to_string(diverged_)));
    st.values.push_back(keyValue("unusable_samples", std::to_string(unusable_)));
    std::string contacts;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (measured_.inContact(leg)) contacts += std::string(contacts.empty() ? "" : " ") + kLegNames[leg];
    }
    st.values.push_back(keyValue("contacts", contacts));
    if (estimator_) {
      const StateEstimate& e = estimator_->estimate();
      char buffer[96];
      std::snprintf(buffer, sizeof(buffer), "%.2f %.2f %.2f %.2f", e.contact_probability[0],
                    e.contact_probability[1], e.contact_probability[2], e.contact_probability[3]);
      st.values.push_back(keyValue("contact_probability", buffer));
      std::snprintf(buffer, sizeof(buffer), "%.4g",
                    std::sqrt(std::max(0.0, e.covariance.block<3, 3>(3, 3).trace())));
      st.values.push_back(keyValue("velocity_std", buffer));  // m/s, sqrt(trace(P_vv))
    }
    return st;
  }

  ros::NodeHandle nh_;
  bool lockstep_ = false;
  LegFrames legs_;
  std::unique_ptr<RobotModel> model_;
  std::unique_ptr<WholeBodyController> wbc_;
  EstimatorKind kind_ = EstimatorKind::kInvariantEkf;
  std::unique_ptr<StateEstimator> estimator_;  // null with ~estimator:=ground_truth
  long mpc_period_ = 10;
  long latency_steps_ = 10;
  double policy_wait_timeout_ = 5.0;
  double first_policy_timeout_ = 120.0;
  double diagnostics_period_ = 0.1;
  double next_diagnostics_ = 0.0;
  long publish_every_ = 10;

  std::vector<Slot> queue_;  // ring buffer, sized in the constructor
  int queue_head_ = 0;
  int queue_size_ = 0;
  Policy active_;
  Policy no_policy_;  // never valid: what the WBC is given when the estimate is unusable
  bool have_active_ = false;
  bool received_first_ = false;
  bool mpc_seen_ = false;
  long last_policy_tick_ = -1;
  long gave_up_tick_ = -1;
  long first_tick_ = 0;
  bool first_tick_known_ = false;

  // The sample being processed (waiting for a policy or for the initialisation's truth).
  bool pending_ = false;
  ros::Time pending_stamp_;
  SensorData::ConstPtr pending_sensors_;
  RobotState::ConstPtr pending_truth_;  // ~estimator:=ground_truth
  bool estimated_ = false;              // the estimator has used the pending sample
  ros::WallTime pending_since_;
  ros::Time last_state_stamp_;
  bool answered_last_ = false;

  // Estimator.
  bool initialized_ = false;
  std::uint32_t sim_resets_ = 0;
  RobotState::ConstPtr init_truth_;
  SensorSample sample_;
  EstimatorStatus last_estimator_status_ = EstimatorStatus::kNotInitialized;
  bool estimate_ok_ = false;
  long updates_ = 0, rejected_non_finite_ = 0, rejected_out_of_order_ = 0, diverged_ = 0,
       unusable_ = 0;

  Eigen::VectorXd q_, v_;
  ContactFlags measured_ = ContactFlags::stance();
  JointTorques tau_ = JointTorques::Zero();
  JointTorqueCommand cmd_;
  RobotState state_msg_;
  bool was_safe_ = false;
  double safe_since_ = 0.0;
  WbcStatus last_status_ = WbcStatus::kPolicyInvalid;

  ros::Publisher torque_pub_, state_pub_, odom_pub_, diag_pub_;
  ros::Subscriber policy_sub_, sensors_sub_, truth_sub_;
  ros::WallTimer wait_timer_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
};

}  // namespace
}  // namespace legged_nmpc

int main(int argc, char** argv) {
  return legged_nmpc::runNode<legged_nmpc::WbcNode>(argc, argv, "wbc");
}
