/// @file mpc_node.cpp
/// ROS node `mpc`: a thin shell around legged_nmpc::Mpc (the real-time-iteration MPC of the
/// scenario runner), run in its own thread.
///
/// Every MPC tick (the states whose step is a multiple of round(1 / (rate_hz dt)), as in
/// runner/closed_loop.h) the state of that tick is handed to the solver thread, which runs
/// Mpc::update(t, s) and publishes the policy stamped t. If the solver is still busy when the
/// next tick comes, that tick waits (lockstep: the simulator waits for the wbc, which waits for
/// this policy, so no tick is lost and the run is deterministic) or, in real time, the newest
/// waiting tick replaces an older one.
///
/// Start-up: the robot stands (mpc.yaml's initial_gait, zero command) for ~stand_time seconds of
/// sim time after the first tick; then ~gait is requested and the command (~vx, ~vy, ~wz) set.
/// cmd_vel (geometry_msgs/Twist: linear.x, linear.y, angular.z, heading frame) and gait
/// (std_msgs/String, a name of gaits.yaml) change them at any time (before the start they
/// replace the start values). Commands are clamped to task.yaml's limits (info, throttled);
/// a NaN component is rejected with a warning and the previous command stays; the rejections
/// are counted in the diagnostics (rejected_cmd_vel), so a monitor sees that they happened.
///
/// Publishes: mpc_policy (legged_nmpc/MpcPolicy), /diagnostics (name "mpc": status, SQP status,
/// iterations, theta, cost, solve ms with p50/p99 over the last 1000 updates, gait, command =
/// the request, tracked_command = the acceleration-limited command the plan starts from,
/// rejected_cmd_vel = the non-finite cmd_vel messages rejected since the start),
/// mpc_base_path (nav_msgs/Path) and mpc_markers (visualization_msgs/MarkerArray, see
/// mpc_markers.h) every ~marker_period s of sim time.
/// Parameters (private): pacing (realtime | lockstep), robot_yaml, task_yaml, gaits_yaml,
/// mpc_yaml (config/anymal_c/ of the package), gait (trot), vx (0.5), vy (0), wz (0),
/// stand_time (0.5 s), marker_period (0.1 s), send_gains (mpc.yaml's sqp.use_feedback_policy).

#include <ros/ros.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Path.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <legged_nmpc/MpcPolicy.h>
#include <legged_nmpc/RobotState.h>

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "conversions.h"
#include "diagnostics.h"
#include "node_main.h"
#include "mpc_markers.h"
#include "legged_nmpc/control/wbc_settings.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/mpc/mpc.h"
#include "legged_nmpc/mpc/mpc_settings.h"
#include "legged_nmpc/runner/settings_check.h"
#include "legged_nmpc/ocp/gait/gait.h"
#include "legged_nmpc/ocp/dynamics/measured_state.h"
#include "legged_nmpc/ocp/task_settings.h"
#include "legged_nmpc/sim/sim_settings.h"

namespace legged_nmpc {
namespace {

constexpr double kDt = kControlTimestep;  // the simulator's step


class MpcNode {
 public:
  MpcNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    const std::string config = std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/";
    lockstep_ = lockstepPacing(pnh);
    legs_ = loadLegFrames(pnh.param<std::string>("robot_yaml", config + "robot.yaml"));
    const TaskSettings task = loadTaskSettings(pnh.param<std::string>("task_yaml",
                                                                      config + "task.yaml"));
    const GaitLibrary gaits = loadGaitLibrary(pnh.param<std::string>("gaits_yaml",
                                                                     config + "gaits.yaml"));
    const std::string mpc_yaml = pnh.param<std::string>("mpc_yaml", config + "mpc.yaml");
    const std::string wbc_yaml = pnh.param<std::string>("wbc_yaml", config + "wbc.yaml");
    const MpcSettings settings = loadMpcSettings(mpc_yaml);
    // The WBC settings serve the check that the MPC's policies reach the wbc node before they
    // go stale.
    const WbcSettings wbc_settings = loadWbcSettings(wbc_yaml);
    checkSettingsFitTogether(settings, wbc_settings, gaits, mpc_yaml, wbc_yaml,
                             pnh.param<std::string>("gaits_yaml", config + "gaits.yaml"));
    start_gait_ = pnh.param<std::string>("gait", "trot");
    if (!gaits.contains(start_gait_)) {
      std::string known;
      for (const std::string& name : gaits.names()) known += " " + name;
      throw std::invalid_argument("~gait '" + start_gait_ + "' is not in gaits.yaml:" + known);
    }
    start_command_ = {pnh.param("vx", 0.5), pnh.param("vy", 0.0), pnh.param("wz", 0.0)};
    stand_time_ = pnh.param("stand_time", 0.5);
    marker_period_ = pnh.param("marker_period", 0.1);
    send_gains_ = pnh.param("send_gains", settings.sqp.use_feedback_policy);
    period_ = settings.periodSteps(kDt);

    model_ = std::make_unique<RobotModel>(loadRobotModel(legs_));
    mpc_ = std::make_unique<Mpc>(*model_, legs_, task, gaits, settings, 0.0);
    data_ = std::make_unique<RobotData>(*model_);
    MpcMarkerSettings marker_settings;
    marker_settings.friction_coefficient = task.friction_cone.friction_coefficient;
    markers_ = std::make_unique<MpcMarkers>(*model_, marker_settings);
    q_ = Eigen::VectorXd::Zero(model_->nq());
    v_ = Eigen::VectorXd::Zero(model_->nv());
    solve_ms_.assign(1000, 0.0);
    sorted_ms_.assign(1000, 0.0);
    gait_ = settings.initial_gait;

    // Latched: a wbc that connects after a policy went out (start-up race) still gets it; in
    // lockstep nothing else would follow, since the simulator waits for that policy.
    policy_pub_ = nh.advertise<MpcPolicy>("mpc_policy", 10, true);
    diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
    path_pub_ = nh.advertise<nav_msgs::Path>("mpc_base_path", 1);
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("mpc_markers", 1);
    state_sub_ = nh.subscribe("robot_state", 10, &MpcNode::onState, this,
                              ros::TransportHints().tcpNoDelay());
    cmd_sub_ = nh.subscribe("cmd_vel", 10, &MpcNode::onCmdVel, this);
    gait_sub_ = nh.subscribe("gait", 10, &MpcNode::onGait, this);
    solver_thread_ = std::thread([this] { solverLoop(); });
    ROS_INFO("mpc: %s pacing, %g Hz (every %ld steps), then %s at (%.2f, %.2f, %.2f) after "
             "%.2f s",
             lockstep_ ? "lockstep" : "realtime", settings.rate_hz, period_, start_gait_.c_str(),
             start_command_.forward, start_command_.lateral, start_command_.yaw_rate,
             stand_time_);
  }

  ~MpcNode() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (solver_thread_.joinable()) solver_thread_.join();
  }

 private:
  // ROS callbacks (spinner thread) ---------------------------------------------------------
  void onState(const RobotState::ConstPtr& msg) {
    const long step = std::lround(msg->header.stamp.toSec() / kDt);
    if (step % period_ != 0 || step <= last_tick_) return;
    last_tick_ = step;
    std::unique_lock<std::mutex> lock(mutex_);
    if (lockstep_) {
      // At most one tick can wait (see the file comment); keep the order if ever more.
      ticks_.push_back(msg);
    } else {
      ticks_.clear();
      ticks_.push_back(msg);
    }
    cv_.notify_all();
  }

  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg) {
    if (!std::isfinite(msg->linear.x) || !std::isfinite(msg->linear.y) ||
        !std::isfinite(msg->angular.z)) {
      ROS_WARN_THROTTLE(1.0, "mpc: cmd_vel (%g, %g, %g) is not finite: rejected, the previous "
                        "command stays", msg->linear.x, msg->linear.y, msg->angular.z);
      ++rejected_cmd_vel_;
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    pending_command_ = VelocityCommand{msg->linear.x, msg->linear.y, msg->angular.z};
    has_pending_command_ = true;
  }

  void onGait(const std_msgs::String::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_gaits_.push_back(msg->data);
  }

  // Solver thread ---------------------------------------------------------------------------
  void solverLoop() {
    while (true) {
      RobotState::ConstPtr state;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return stop_ || !ticks_.empty(); });
        if (stop_) return;
        state = ticks_.front();
        ticks_.pop_front();
      }
      update(*state);
    }
  }

  void applyRequests(double t) {
    VelocityCommand command;
    bool has_command = false;
    std::vector<std::string> gaits;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      has_command = has_pending_command_;
      command = pending_command_;
      has_pending_command_ = false;
      gaits.swap(pending_gaits_);
    }
    if (!started_) {
      // Before the start, requests replace the start values.
      if (has_command) start_command_ = command;
      if (!gaits.empty()) start_gait_ = gaits.back();
      if (t < first_tick_time_ + stand_time_ - 1e-9) return;
      started_ = true;
      has_command = true;
      command = start_command_;
      gaits = {start_gait_};
    }
    if (has_command) {
      const MpcStatus status = mpc_->setCommand(command);
      if (status == MpcStatus::kCommandClamped) {
        ROS_INFO_THROTTLE(1.0, "mpc: command (%g, %g, %g) clamped to (%g, %g, %g)",
                          command.forward, command.lateral, command.yaw_rate,
                          mpc_->command().forward, mpc_->command().lateral,
                          mpc_->command().yaw_rate);
      } else if (status != MpcStatus::kOk) {
        ROS_WARN("mpc: command rejected: %s", mpc_->lastError().c_str());
      }
    }
    for (const std::string& gait : gaits) {
      double switch_time = 0.0;
      if (mpc_->requestGait(gait, t, &switch_time) == MpcStatus::kOk) {
        ROS_INFO("mpc: gait %s requested at %.3f s, switches at %.3f s", gait.c_str(), t,
                 switch_time);
        gait_ = gait;
      } else {
        ROS_WARN("mpc: gait '%s' rejected: %s", gait.c_str(), mpc_->lastError().c_str());
      }
    }
  }

  void update(const RobotState& state) {
    const double t = state.header.stamp.toSec();
    if (!have_first_tick_) {
      first_tick_time_ = t;
      have_first_tick_ = true;
    }
    applyRequests(t);
    for (int i = 0; i < 18; ++i) {
      q_(i) = state.q[i];
      v_(i) = state.v[i];
    }
    const Policy* policy = nullptr;
    try {
      measuredCentroidalState(*model_, *data_, q_, v_, &s_);
      policy = &mpc_->update(t, s_);
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(1.0, "mpc: %s", e.what());
      policy = &mpc_->policy();
    }
    const MpcUpdateInfo& info = mpc_->info();
    if (info.status == MpcStatus::kOk) {
      consecutive_failures_ = 0;
    } else {
      ++consecutive_failures_;
      ROS_WARN_THROTTLE(1.0, "mpc: update at %.3f s: %s (%s); the previous policy stays", t,
                        to_string(info.status), to_string(info.sqp_status));
    }
    // Published also after a failed update (the previous policy, valid or not): in lockstep
    // the wbc waits for every tick's answer.
    if (policy->horizon() > 0 && !policy->times.empty()) {
      ros_conversions::policyToMsg(*policy, send_gains_, &policy_msg_);
      policy_msg_.header.stamp = state.header.stamp;
      policy_msg_.header.frame_id = "world";
      policy_pub_.publish(policy_msg_);
    }
    solve_ms_[static_cast<std::size_t>(solve_count_ % static_cast<long>(solve_ms_.size()))] =
        info.solve_ms;
    ++solve_count_;
    publishDiagnostics(state.header.stamp, info);
    if (policy->valid && t >= next_markers_ - 1e-9) {
      markers_->build(*policy, state.header.stamp, &path_msg_, &marker_msg_);
      path_pub_.publish(path_msg_);
      marker_pub_.publish(marker_msg_);
      next_markers_ = t + marker_period_;
    }
  }

  void publishDiagnostics(const ros::Time& stamp, const MpcUpdateInfo& info) {
    const std::size_t n = static_cast<std::size_t>(
        std::min<long>(solve_count_, static_cast<long>(solve_ms_.size())));
    std::copy(solve_ms_.begin(), solve_ms_.begin() + static_cast<long>(n), sorted_ms_.begin());
    std::sort(sorted_ms_.begin(), sorted_ms_.begin() + static_cast<long>(n));
    const auto quantile = [&](double p) {
      return n == 0 ? 0.0 : sorted_ms_[std::min(n - 1, static_cast<std::size_t>(p * n))];
    };
    diagnostic_msgs::DiagnosticArray array;
    array.header.stamp = stamp;
    diagnostic_msgs::DiagnosticStatus st;
    st.name = "mpc";
    st.hardware_id = "legged_nmpc";
    const bool ok = info.status == MpcStatus::kOk;
    st.level = ok ? diagnostic_msgs::DiagnosticStatus::OK
               : consecutive_failures_ >= 3 ? diagnostic_msgs::DiagnosticStatus::ERROR
                                            : diagnostic_msgs::DiagnosticStatus::WARN;
    st.message = ok ? "solver ok" : std::string("update: ") + to_string(info.status);
    st.values.push_back(keyValue("status", to_string(info.status)));
    st.values.push_back(keyValue("sqp_status", to_string(info.sqp_status)));
    st.values.push_back(keyValue("iterations", std::to_string(info.sqp_iterations)));
    st.values.push_back(keyValue("theta", formatNumber("%.3e", info.constraint_violation)));
    st.values.push_back(keyValue("cost", formatNumber("%.6g", info.cost)));
    st.values.push_back(keyValue("solve_ms", formatNumber("%.3f", info.solve_ms)));
    st.values.push_back(keyValue("solve_ms_p50", formatNumber("%.3f", quantile(0.5))));
    st.values.push_back(keyValue("solve_ms_p99", formatNumber("%.3f", quantile(0.99))));
    st.values.push_back(keyValue("updates", std::to_string(info.updates)));
    st.values.push_back(keyValue("failures", std::to_string(info.failures)));
    st.values.push_back(keyValue("gait", gait_));
    const VelocityCommand& c = mpc_->command();
    st.values.push_back(keyValue("command", formatNumber("%.3f", c.forward) + " " +
                                                formatNumber("%.3f", c.lateral) + " " +
                                                formatNumber("%.3f", c.yaw_rate)));
    const VelocityCommand& tc = mpc_->trackedCommand();
    st.values.push_back(keyValue("tracked_command", formatNumber("%.3f", tc.forward) + " " +
                                                        formatNumber("%.3f", tc.lateral) + " " +
                                                        formatNumber("%.3f", tc.yaw_rate)));
    const Eigen::Vector3d& f_ext = mpc_->externalForce();
    st.values.push_back(keyValue("external_force", formatNumber("%.1f", f_ext.x()) + " " +
                                                       formatNumber("%.1f", f_ext.y()) + " " +
                                                       formatNumber("%.1f", f_ext.z())));
    st.values.push_back(keyValue("rejected_cmd_vel", std::to_string(rejected_cmd_vel_.load())));
    array.status.push_back(st);
    diag_pub_.publish(array);
  }

  bool lockstep_ = false;
  LegFrames legs_;
  std::unique_ptr<RobotModel> model_;
  std::unique_ptr<Mpc> mpc_;
  std::unique_ptr<RobotData> data_;  // workspace of measuredCentroidalState
  StateVector s_ = StateVector::Zero();
  std::unique_ptr<MpcMarkers> markers_;
  long period_ = 10;
  long last_tick_ = -1;

  // Shared with the spinner thread (mutex_).
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<RobotState::ConstPtr> ticks_;
  bool stop_ = false;
  VelocityCommand pending_command_;
  bool has_pending_command_ = false;
  std::vector<std::string> pending_gaits_;
  // Counted on the spinner thread, read by the solver thread's diagnostics.
  std::atomic<long> rejected_cmd_vel_{0};

  // Solver thread only.
  std::string start_gait_;
  VelocityCommand start_command_;
  double stand_time_ = 0.5;
  bool started_ = false;
  bool have_first_tick_ = false;
  double first_tick_time_ = 0.0;
  std::string gait_;
  int consecutive_failures_ = 0;
  std::vector<double> solve_ms_, sorted_ms_;
  long solve_count_ = 0;
  double marker_period_ = 0.1;
  double next_markers_ = 0.0;
  bool send_gains_ = true;
  Eigen::VectorXd q_, v_;
  MpcPolicy policy_msg_;
  nav_msgs::Path path_msg_;
  visualization_msgs::MarkerArray marker_msg_;

  ros::Publisher policy_pub_, diag_pub_, path_pub_, marker_pub_;
  ros::Subscriber state_sub_, cmd_sub_, gait_sub_;
  std::thread solver_thread_;
};

}  // namespace
}  // namespace legged_nmpc

int main(int argc, char** argv) {
  return legged_nmpc::runNode<legged_nmpc::MpcNode>(argc, argv, "mpc");
}
