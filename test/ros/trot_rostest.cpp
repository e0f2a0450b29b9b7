// rostest node of the closed loop through ROS (test/ros/trot.test, gait_switch.test,
// mpc_killed.test): sim + mpc + wbc of launch/trot.launch in lockstep. One binary, the .test
// file selects the case with --gtest_filter and sets its parameters. The robot's real motion
// (distance, falls, velocities) is read from the simulator's ground_truth; robot_state is the
// wbc node's state estimate, which the controllers run on (compared with the truth here).
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Twist.h>
#include <legged_nmpc/MpcPolicy.h>
#include <legged_nmpc/RobotState.h>
#include <nav_msgs/Path.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "legged_nmpc/control/wbc_settings.h"
#include "legged_nmpc/mpc/mpc_settings.h"
#include "legged_nmpc/ocp/gait/gait.h"
#include "legged_nmpc/runner/run_metrics.h"
#include "ros/ros_test_utils.h"

namespace legged_nmpc {
namespace {

using ros_test::Latest;

std::string value(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key) {
  for (const auto& kv : s.values) {
    if (kv.key == key) return kv.value;
  }
  return "";
}

bool finite(const geometry_msgs::Point& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

/// Everything the checks need, recorded from the topics.
class Recorder {
 public:
  explicit Recorder(ros::NodeHandle& nh) {
    state_ = std::make_unique<Latest<RobotState>>(nh, "ground_truth");
    state_->onMessage([this](const RobotState& s) { onState(s); });
    estimate_ = std::make_unique<Latest<RobotState>>(nh, "robot_state");
    estimate_->onMessage([this](const RobotState& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      v_est_[std::lround(s.header.stamp.toSec() / 0.001)] = Eigen::Vector3d(s.v[0], s.v[1], s.v[2]);
    });
    diag_sub_ = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 100, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& s : msg->status) {
            if (s.name == "mpc") {
              mpc_levels_.push_back(s.level);
              last_mpc_ = s;
              gaits_seen_.push_back(value(s, "gait"));
              commands_seen_.insert(value(s, "command"));
              const std::string rejected = value(s, "rejected_cmd_vel");
              rejected_cmd_vel_ = rejected.empty() ? -1 : std::stol(rejected);
            } else if (s.name == "state_estimator") {
              estimator_names_.insert(value(s, "estimator"));
              last_estimator_ = s;
            } else if (s.name == "wbc") {
              if (value(s, "safe_mode") == "true") {
                const double since = std::stod(value(s, "safe_mode_since"));
                if (safe_entries_.empty() || safe_entries_.back() != since) {
                  safe_entries_.push_back(since);
                }
              }
            }
          }
        });
    markers_ = std::make_unique<Latest<visualization_msgs::MarkerArray>>(nh, "mpc_markers");
    path_ = std::make_unique<Latest<nav_msgs::Path>>(nh, "mpc_base_path");
  }

  // Unsubscribes first: the spinner threads must not run a callback on destroyed members.
  ~Recorder() {
    diag_sub_.shutdown();
    state_.reset();
    estimate_.reset();
    markers_.reset();
    path_.reset();
  }
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void onState(const RobotState& s) {
    // Called under Latest's lock; our own data under mutex_.
    std::lock_guard<std::mutex> lock(mutex_);
    RunSample sample;
    sample.t = s.header.stamp.toSec();
    if (!samples_.empty() && sample.t <= samples_.back().t) return;  // republished
    sample.p_WB = Eigen::Vector3d(s.q[0], s.q[1], s.q[2]);
    sample.theta_WB = Eigen::Vector3d(s.q[3], s.q[4], s.q[5]);
    sample.v_WB = Eigen::Vector3d(s.v[0], s.v[1], s.v[2]);
    sample.non_foot_contacts = s.non_foot_contacts;
    samples_.push_back(sample);
    const std::string fall = fallReason(sample, FallCriteria{});
    if (!fall.empty() && fall_.empty()) {
      fall_ = fall;
      fall_time_ = sample.t;
    }
  }

  bool waitForTime(double t, double wall_timeout) {
    return state_->waitFor([&](const RobotState& s) { return s.header.stamp.toSec() >= t; },
                           wall_timeout);
  }
  double now() const { return state_->latest() ? state_->latest()->header.stamp.toSec() : 0.0; }

  // Sample nearest to t (samples are 1 ms apart).
  RunSample at(double t) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const RunSample& s : samples_) {
      if (s.t >= t - 1e-9) return s;
    }
    return samples_.empty() ? RunSample{} : samples_.back();
  }
  // RMS over [t0, t1] of the difference between the estimated (robot_state) and the true
  // (ground_truth) base velocity at the same stamps, and the number of stamps compared.
  std::pair<double, int> velocityEstimateRms(double t0, double t1) const {
    std::lock_guard<std::mutex> lock(mutex_);
    double sum = 0.0;
    int n = 0;
    for (const RunSample& s : samples_) {
      if (s.t < t0 - 1e-9 || s.t > t1 + 1e-9) continue;
      const auto it = v_est_.find(std::lround(s.t / 0.001));
      if (it == v_est_.end()) continue;
      sum += (it->second - s.v_WB).squaredNorm();
      ++n;
    }
    return {n > 0 ? std::sqrt(sum / n) : std::numeric_limits<double>::quiet_NaN(), n};
  }
  // Mean horizontal base velocity over [t0, t1) in the heading frame (the frame of cmd_vel:
  // world rotated by the base's yaw), (forward, lateral), and the number of samples.
  std::pair<Eigen::Vector2d, int> meanHeadingVelocity(double t0, double t1) const {
    std::lock_guard<std::mutex> lock(mutex_);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int n = 0;
    for (const RunSample& s : samples_) {
      if (s.t < t0 - 1e-9 || s.t >= t1 - 1e-9) continue;
      const double c = std::cos(s.theta_WB.x()), sn = std::sin(s.theta_WB.x());  // yaw (ZYX)
      sum += Eigen::Vector2d(c * s.v_WB.x() + sn * s.v_WB.y(), -sn * s.v_WB.x() + c * s.v_WB.y());
      ++n;
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {n > 0 ? Eigen::Vector2d(sum / n) : Eigen::Vector2d(nan, nan), n};
  }

  std::unique_ptr<Latest<RobotState>> state_;     // ground truth
  std::unique_ptr<Latest<RobotState>> estimate_;  // robot_state: the wbc's estimate
  std::unique_ptr<Latest<visualization_msgs::MarkerArray>> markers_;
  std::unique_ptr<Latest<nav_msgs::Path>> path_;
  ros::Subscriber diag_sub_;
  mutable std::mutex mutex_;
  std::vector<RunSample> samples_;
  std::string fall_;
  double fall_time_ = -1.0;
  std::vector<int> mpc_levels_;
  diagnostic_msgs::DiagnosticStatus last_mpc_;
  std::vector<std::string> gaits_seen_;
  std::set<std::string> commands_seen_;
  long rejected_cmd_vel_ = -1;  // the latest mpc diagnostics' rejected_cmd_vel (-1: none yet)
  std::vector<double> safe_entries_;  // sim times at which the wbc entered its safe mode
  std::unordered_map<long, Eigen::Vector3d> v_est_;  // estimated v_WB by step
  std::set<std::string> estimator_names_;  // "estimator" of the state_estimator diagnostics
  diagnostic_msgs::DiagnosticStatus last_estimator_;
};

class ThroughRos : public ::testing::Test {
 protected:
  void SetUp() override {
    nh_ = std::make_unique<ros::NodeHandle>();
    pnh_ = std::make_unique<ros::NodeHandle>("~");
    rec_ = std::make_unique<Recorder>(*nh_);
    stand_time_ = pnh_->param("stand_time", 0.5);
    wall_timeout_ = pnh_->param("wall_timeout", 600.0);
    ASSERT_TRUE(rec_->state_->waitForAny(60.0)) << "no ground_truth";
  }

  void expectNoFall() {
    std::lock_guard<std::mutex> lock(rec_->mutex_);
    EXPECT_EQ(rec_->fall_, "") << "fell at " << rec_->fall_time_ << " s";
  }

  std::unique_ptr<ros::NodeHandle> nh_, pnh_;
  std::unique_ptr<Recorder> rec_;
  double stand_time_ = 0.5;
  double wall_timeout_ = 600.0;
};

// The command (~vx of the mpc node) for `duration` s of sim time: distance, no fall, solver OK,
// and the true base velocity (ground_truth) within 10 % of the command before and after a NaN
// cmd_vel in the middle, which the mpc node rejects and counts (rejected_cmd_vel rises by one);
// every marker topic is finite, in "world". The loop runs on the state estimate: the wbc's
// diagnostics name ~expected_estimator and the estimated base velocity follows the true one (RMS
// over the run <= ~max_velocity_rms).
TEST_F(ThroughRos, TrotsRejectsNanCommandsAndPublishesMarkers) {
  const double duration = pnh_->param("duration", 10.0);
  const double min_distance = pnh_->param("min_distance", 4.0);
  const double nan_time = pnh_->param("nan_time", 5.0);
  const double velocity_tolerance = pnh_->param("velocity_tolerance", 0.1);  // of |command|
  const std::string expected_estimator =
      pnh_->param<std::string>("expected_estimator", "invariant_ekf");
  const double max_velocity_rms = pnh_->param("max_velocity_rms", 0.05);
  double vx = 0.0;
  ASSERT_TRUE(nh_->getParam("/mpc/vx", vx)) << "the mpc node's ~vx (the command) is not set";
  ASSERT_GT(vx, 0.0) << "this test needs a forward command";
  ros::Publisher cmd_pub = nh_->advertise<geometry_msgs::Twist>("cmd_vel", 1);

  const double t_start = stand_time_;
  const double t_end = t_start + duration;

  // The averaging windows, from the settings the mpc node runs on. The trot is requested at
  // t_start and starts at the first cycle boundary of the initial gait at or after t_start +
  // gait_switch_lead_time; the tracked command reaches vx after vx / command_acceleration.linear.
  // One more trot cycle lets the base take up the command (the first steps accelerate it). Each
  // window is a whole number of trot cycles: in a trot the base surges within every cycle (each
  // diagonal stance decelerates, then pushes, the body), so a mean over part of a cycle is biased
  // by the phase it covers; over whole cycles that periodic part averages out.
  const std::string config = std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/";
  const MpcSettings mpc = loadMpcSettings(config + "mpc.yaml");
  const GaitLibrary gaits = loadGaitLibrary(config + "gaits.yaml");
  const double cycle = gaits.at("trot").duration();
  const double t_trot =
      t_start + mpc.gait_switch_lead_time + gaits.at(mpc.initial_gait).duration();  // at latest
  const double t_settled =
      std::max(t_trot, t_start + vx / mpc.command_acceleration.linear) + cycle;
  const auto whole_cycles = [&](double t0, double t1) {
    return std::make_pair(t0, t0 + std::floor((t1 - t0) / cycle + 1e-9) * cycle);
  };
  const auto before_nan = whole_cycles(t_settled, nan_time);
  const auto after_nan = whole_cycles(nan_time, t_end);
  ASSERT_GT(before_nan.second, before_nan.first) << "no whole trot cycle before nan_time";
  ASSERT_GT(after_nan.second, after_nan.first) << "no whole trot cycle after nan_time";

  ASSERT_TRUE(rec_->waitForTime(nan_time, wall_timeout_)) << "sim time stuck at " << rec_->now();
  // The message must reach the mpc: wait for its subscription, then publish it once.
  ASSERT_TRUE(ros_test::waitUntil([&] { return cmd_pub.getNumSubscribers() > 0; }, 30.0))
      << "the mpc node did not subscribe cmd_vel within 30 s (wall)";
  long rejected_before = -1;
  {
    std::lock_guard<std::mutex> lock(rec_->mutex_);
    rejected_before = rec_->rejected_cmd_vel_;
  }
  ASSERT_GE(rejected_before, 0) << "the mpc diagnostics have no rejected_cmd_vel";
  geometry_msgs::Twist nan_cmd;
  nan_cmd.linear.x = std::numeric_limits<double>::quiet_NaN();
  cmd_pub.publish(nan_cmd);
  double t_rejected = -1.0;
  EXPECT_TRUE(ros_test::waitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(rec_->mutex_);
        return rec_->rejected_cmd_vel_ > rejected_before;
      },
      60.0))
      << "the mpc never counted the NaN cmd_vel as rejected (rejected_cmd_vel stayed "
      << rejected_before << ")";
  t_rejected = rec_->now();
  ASSERT_TRUE(rec_->waitForTime(t_end, wall_timeout_)) << "sim time stuck at " << rec_->now();

  expectNoFall();
  const RunSample a = rec_->at(t_start), b = rec_->at(t_end);
  const double distance = (b.p_WB - a.p_WB).head<2>().norm();
  EXPECT_GE(distance, min_distance);
  for (const auto& [window, label] : {std::make_pair(before_nan, "before the NaN command"),
                                      std::make_pair(after_nan, "after the NaN command")}) {
    const auto [v, n] = rec_->meanHeadingVelocity(window.first, window.second);
    EXPECT_GT(n, static_cast<int>(0.9 * (window.second - window.first) / 0.001)) << label;
    EXPECT_NEAR(v.x(), vx, velocity_tolerance * vx) << "mean forward velocity " << label;
    EXPECT_NEAR(v.y(), 0.0, velocity_tolerance * vx) << "mean lateral velocity " << label;
    std::printf("[ RESULT ] mean true velocity over [%.2f, %.2f) s (%d trot cycles) %s: "
                "v_x %.4f, v_y %.4f m/s for %.3f (tolerance %.3f)\n",
                window.first, window.second,
                static_cast<int>(std::lround((window.second - window.first) / cycle)), label,
                v.x(), v.y(), vx, velocity_tolerance * vx);
  }
  {
    std::lock_guard<std::mutex> lock(rec_->mutex_);
    EXPECT_EQ(rec_->rejected_cmd_vel_, rejected_before + 1) << "one NaN cmd_vel was published";
    std::printf("[ RESULT ] rejected_cmd_vel %ld -> %ld (rejection seen by %.3f s sim time, "
                "published at %.3f s)\n",
                rejected_before, rec_->rejected_cmd_vel_, t_rejected, nan_time);
  }
  // On the estimate.
  const auto [v_rms, compared] = rec_->velocityEstimateRms(0.0, t_end);
  EXPECT_GT(compared, static_cast<int>(0.9 * t_end / 0.001)) << "estimates of too few steps";
  EXPECT_LE(v_rms, max_velocity_rms) << "estimated vs true base velocity, RMS over the run";
  std::printf("[ RESULT ] base velocity estimate vs truth: RMS %.4f m/s over %d steps\n", v_rms,
              compared);
  {
    std::lock_guard<std::mutex> lock(rec_->mutex_);
    EXPECT_EQ(rec_->estimator_names_, std::set<std::string>{expected_estimator});
    EXPECT_EQ(value(rec_->last_estimator_, "status"), "ok") << rec_->last_estimator_.message;
    EXPECT_EQ(value(rec_->last_estimator_, "rejected"), "0");
    std::printf("[ RESULT ] state_estimator diagnostics: %s, updates %s, contacts %s\n",
                rec_->last_estimator_.message.c_str(),
                value(rec_->last_estimator_, "updates").c_str(),
                value(rec_->last_estimator_, "contacts").c_str());
  }
  {
    std::lock_guard<std::mutex> lock(rec_->mutex_);
    ASSERT_FALSE(rec_->mpc_levels_.empty()) << "no mpc /diagnostics";
    int errors = 0;
    for (int level : rec_->mpc_levels_) errors += level == diagnostic_msgs::DiagnosticStatus::ERROR;
    EXPECT_EQ(errors, 0);
    EXPECT_EQ(rec_->last_mpc_.level, diagnostic_msgs::DiagnosticStatus::OK)
        << rec_->last_mpc_.message;
    for (const std::string& c : rec_->commands_seen_) {
      EXPECT_EQ(c.find("nan"), std::string::npos) << "the NaN command reached the MPC: " << c;
    }
  }

  // Markers.
  ASSERT_TRUE(rec_->markers_->waitForAny(5.0));
  ASSERT_TRUE(rec_->path_->waitForAny(5.0));
  const auto markers = rec_->markers_->latest();
  std::set<std::string> ns;
  for (const auto& m : markers->markers) {
    ns.insert(m.ns);
    EXPECT_EQ(m.header.frame_id, "world") << m.ns;
    EXPECT_TRUE(finite(m.pose.position)) << m.ns;
    EXPECT_TRUE(std::isfinite(m.scale.x) && std::isfinite(m.scale.y) && std::isfinite(m.scale.z));
    if (m.type == visualization_msgs::Marker::LINE_STRIP ||
        m.type == visualization_msgs::Marker::TRIANGLE_LIST ||
        m.type == visualization_msgs::Marker::ARROW) {
      EXPECT_FALSE(m.points.empty()) << m.ns << " " << m.id;
    }
    for (const auto& p : m.points) EXPECT_TRUE(finite(p)) << m.ns << " " << m.id;
  }
  for (const char* expected :
       {"foot_trajectory", "contact_force", "friction_cone", "com", "support_polygon"}) {
    EXPECT_EQ(ns.count(expected), 1u) << expected;
  }
  const auto path = rec_->path_->latest();
  EXPECT_EQ(path->header.frame_id, "world");
  ASSERT_FALSE(path->poses.empty());
  for (const auto& pose : path->poses) EXPECT_TRUE(finite(pose.pose.position));
}

// trot -> pace -> trot through the `gait` topic without a fall.
TEST_F(ThroughRos, SwitchesGaitsWithoutFalling) {
  ros::Publisher gait_pub = nh_->advertise<std_msgs::String>("gait", 1, true);
  const std::vector<std::pair<double, std::string>> sequence = {
      {stand_time_ + 2.0, "pace"}, {stand_time_ + 5.0, "trot"}};
  for (const auto& [t, gait] : sequence) {
    ASSERT_TRUE(rec_->waitForTime(t, wall_timeout_)) << "sim time stuck at " << rec_->now();
    std_msgs::String msg;
    msg.data = gait;
    gait_pub.publish(msg);
  }
  ASSERT_TRUE(rec_->waitForTime(stand_time_ + 8.0, wall_timeout_));
  expectNoFall();
  std::lock_guard<std::mutex> lock(rec_->mutex_);
  std::vector<std::string> order;
  for (const std::string& g : rec_->gaits_seen_) {
    if (order.empty() || order.back() != g) order.push_back(g);
  }
  const std::vector<std::string> expected = {"trot", "pace", "trot"};
  std::vector<std::string> tail(order.end() - std::min(order.size(), std::size_t{3}), order.end());
  EXPECT_EQ(tail, expected);
}

// Killing the mpc node: the wbc enters its safe mode within the policy's validity window and
// the robot, standing, does not fall.
TEST_F(ThroughRos, WbcGoesToSafeModeWhenTheMpcDies) {
  const WbcSettings wbc =
      loadWbcSettings(std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/wbc.yaml");
  const double kill_time = pnh_->param("kill_time", 2.0);
  ASSERT_TRUE(rec_->waitForTime(kill_time, wall_timeout_));
  std::size_t entries_before = 0;
  {
    std::lock_guard<std::mutex> lock(rec_->mutex_);
    entries_before = rec_->safe_entries_.size();
    for (double t : rec_->safe_entries_) {
      EXPECT_LT(t, stand_time_) << "safe mode while the mpc runs";
    }
  }
  // The simulator does not wait for the mpc, so sim time runs on while the mpc is killed.
  // `rosnode kill` only asks the node to shut down and returns; the node may publish a policy
  // after that. It has stopped publishing once its mpc_policy publisher is gone from our
  // subscription (it unregisters on shutdown; a dead process drops the connection): the mpc dies
  // in [t_request, t_dead], and no policy starts after t_dead.
  std::mutex policy_mutex;
  double last_policy_stamp = -1.0;
  ros::Subscriber policy_sub = nh_->subscribe<MpcPolicy>(
      "mpc_policy", 10, [&](const MpcPolicy::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(policy_mutex);
        last_policy_stamp = std::max(last_policy_stamp, msg->header.stamp.toSec());
      });
  ASSERT_TRUE(ros_test::waitUntil([&] { return policy_sub.getNumPublishers() > 0; }, 30.0))
      << "no mpc_policy publisher within 30 s (wall)";
  const double t_request = rec_->now();
  ASSERT_EQ(std::system("rosnode kill /mpc > /dev/null"), 0);
  ASSERT_TRUE(ros_test::waitUntil([&] { return policy_sub.getNumPublishers() == 0; }, 60.0))
      << "the mpc's mpc_policy publisher was still there 60 s (wall) after rosnode kill";
  const double t_dead = rec_->now();
  policy_sub.shutdown();
  double t_last_policy = -1.0;
  {
    std::lock_guard<std::mutex> lock(policy_mutex);
    t_last_policy = last_policy_stamp;
  }
  ASSERT_GE(t_last_policy, 0.0) << "no mpc_policy received";
  EXPECT_LE(t_last_policy, t_dead) << "a policy stamped after the mpc was gone";
  ASSERT_TRUE(rec_->waitForTime(t_dead + 3.0, wall_timeout_)) << "sim stuck at " << rec_->now();
  expectNoFall();
  std::lock_guard<std::mutex> lock(rec_->mutex_);
  ASSERT_GT(rec_->safe_entries_.size(), entries_before) << "the wbc never reported safe mode";
  const double safe_since = rec_->safe_entries_[entries_before];
  // The wbc's last policy is stale at most max_policy_age after its start (or policy_validity
  // after its end). It started at or before t_dead, and at most one MPC period after the last one
  // this test received (the mpc writes to its subscribers in turn and may die in between).
  const double stale_after = std::max(wbc.max_policy_age, wbc.policy_validity);
  const double mpc_period =
      1.0 / loadMpcSettings(std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/mpc.yaml")
                .rate_hz;
  EXPECT_LE(safe_since, t_dead + stale_after + 1e-3);
  EXPECT_LE(safe_since, t_last_policy + mpc_period + stale_after + 1e-3)
      << "safe mode later than the last policy's staleness";
  EXPECT_GE(safe_since, t_request) << "safe mode before the kill was requested";
  std::printf("[ RESULT ] kill requested at %.3f s, last policy received stamped %.3f s, mpc "
              "publisher gone by %.3f s, safe mode since %.3f s (sim time)\n",
              t_request, t_last_policy, t_dead, safe_since);
  EXPECT_EQ(rec_->safe_entries_.size(), entries_before + 1) << "it stays in safe mode";
}

}  // namespace
}  // namespace legged_nmpc

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "through_ros_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
