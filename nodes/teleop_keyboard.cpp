/// @file teleop_keyboard.cpp
/// ROS node `teleop_keyboard`: drives the robot from a terminal (Debian ships no teleop
/// package). Run it in its own terminal: `rosrun legged_nmpc teleop_keyboard`.
///
/// Keys: the project's one keyboard map (include/legged_nmpc/runner/keyboard_map.h, shared with
/// the live viewer of legged_nmpc_run): w/s or up/down forward, a/d lateral, q/e or left/right
/// turn, space stop, 1..9 0 gaits in gaits.yaml order, p push sideways (through the
/// simulator's ~push service, kPushForce to the robot's left for kPushDuration), backspace
/// reset (the simulator's ~reset service: standing at the origin), x / escape / Ctrl-C quit.
/// Publishes cmd_vel (geometry_msgs/Twist: linear.x, linear.y, angular.z) at ~rate (10 Hz) and
/// `gait` (std_msgs/String) on a gait key; reads robot_state (the estimate) for the heading of
/// a push; prints the current command.
///
/// Parameters (private): step_linear (0.1 m/s), step_angular (0.1 rad/s), max_linear (1.0 m/s),
/// max_angular (1.0 rad/s), rate (10 Hz), gaits_yaml (config/anymal_c/gaits.yaml),
/// sim_node (mujoco_sim: whose ~push and ~reset services the p and backspace keys call).

#include <ros/ros.h>

#include <geometry_msgs/Twist.h>
#include <legged_nmpc/ApplyPush.h>
#include <legged_nmpc/ResetRobot.h>
#include <legged_nmpc/RobotState.h>
#include <std_msgs/String.h>

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "legged_nmpc/ocp/gait/gait.h"
#include "legged_nmpc/runner/keyboard_map.h"

namespace {

/// Puts the terminal into raw (non-canonical, no echo) mode and restores it on destruction.
class RawTerminal {
 public:
  RawTerminal() {
    active_ = isatty(STDIN_FILENO) && tcgetattr(STDIN_FILENO, &saved_) == 0;
    if (!active_) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    tcsetattr(STDIN_FILENO, TCSANOW, &raw);
  }
  ~RawTerminal() {
    if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;
  bool active() const { return active_; }

 private:
  termios saved_{};
  bool active_ = false;
};

/// Reads one key within @p timeout_ms (0 if none), as keyboard_map.h's key codes: a printable
/// key is its character, the terminal's arrow sequences (ESC [ A..D), backspace (DEL or BS)
/// and a lone escape are the kKey* constants, Ctrl-C is 3.
int readKey(int timeout_ms) {
  using namespace legged_nmpc;
  pollfd fd{STDIN_FILENO, POLLIN, 0};
  if (poll(&fd, 1, timeout_ms) <= 0) return 0;
  unsigned char c = 0;
  if (read(STDIN_FILENO, &c, 1) != 1) return 0;
  if (c == 127 || c == 8) return kKeyBackspace;
  if (c != 27) return c;
  unsigned char seq[2] = {0, 0};
  if (poll(&fd, 1, 10) <= 0 || read(STDIN_FILENO, &seq[0], 1) != 1) return kKeyEscape;
  if (poll(&fd, 1, 10) <= 0 || read(STDIN_FILENO, &seq[1], 1) != 1) return kKeyEscape;
  if (seq[0] != '[') return kKeyEscape;
  switch (seq[1]) {
    case 'A': return kKeyUp;
    case 'B': return kKeyDown;
    case 'C': return kKeyRight;
    case 'D': return kKeyLeft;
    default: return 0;  // another escape sequence: no key of the map
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace legged_nmpc;
  ros::init(argc, argv, "teleop_keyboard");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  TeleopLimits limits;
  limits.step_linear = pnh.param("step_linear", limits.step_linear);
  limits.step_angular = pnh.param("step_angular", limits.step_angular);
  limits.max_linear = pnh.param("max_linear", limits.max_linear);
  limits.max_angular = pnh.param("max_angular", limits.max_angular);
  const double rate = pnh.param("rate", 10.0);
  const std::string sim_node = pnh.param<std::string>("sim_node", "mujoco_sim");
  const std::string gaits_yaml = pnh.param<std::string>(
      "gaits_yaml", std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/gaits.yaml");
  std::vector<std::string> gaits;
  try {
    gaits = loadGaitLibrary(gaits_yaml).names();
  } catch (const std::exception& e) {
    ROS_FATAL("teleop_keyboard: %s", e.what());
    return 1;
  }
  if (!(rate > 0.0) || !(limits.step_linear > 0.0) || !(limits.step_angular > 0.0) ||
      !(limits.max_linear > 0.0) || !(limits.max_angular > 0.0)) {
    ROS_FATAL("teleop_keyboard: rate, step_linear, step_angular, max_linear and max_angular "
              "must be > 0");
    return 1;
  }
  ros::Publisher cmd_pub = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  ros::Publisher gait_pub = nh.advertise<std_msgs::String>("gait", 1, true);
  double yaw = 0.0;  // heading of the estimate, for the push direction
  ros::Subscriber state_sub = nh.subscribe<legged_nmpc::RobotState>(
      "robot_state", 1, [&yaw](const legged_nmpc::RobotState::ConstPtr& msg) { yaw = msg->q[3]; });
  ros::ServiceClient push_client = nh.serviceClient<legged_nmpc::ApplyPush>(sim_node + "/push");
  ros::ServiceClient reset_client =
      nh.serviceClient<legged_nmpc::ResetRobot>(sim_node + "/reset");

  RawTerminal terminal;
  if (!terminal.active()) {
    ROS_FATAL("teleop_keyboard: stdin is not a terminal (start it with rosrun in a terminal, or "
              "launch-prefix=\"xterm -e\")");
    return 1;
  }
  std::printf("teleop_keyboard:\n");
  for (const std::string& line : teleopKeyHelp(limits, gaits)) {
    std::printf("  %s\n", line.c_str());
  }

  TeleopCommand command(limits);
  std::string gait = "(unchanged)", last_event;
  ros::WallTime next_publish = ros::WallTime::now();
  while (ros::ok()) {
    const int key = readKey(20);
    const TeleopAction action = key == 0 ? TeleopAction{} : teleopActionForKey(key);
    bool changed = command.apply(action);
    switch (action.kind) {
      case TeleopActionKind::kGait:
        if (action.gait_index >= 0 && action.gait_index < static_cast<int>(gaits.size())) {
          gait = gaits[static_cast<std::size_t>(action.gait_index)];
          std_msgs::String msg;
          msg.data = gait;
          gait_pub.publish(msg);
          changed = true;
        }
        break;
      case TeleopActionKind::kPush: {
        legged_nmpc::ApplyPush srv;
        const Eigen::Vector3d f = teleopPushForceWorld(yaw);
        srv.request.force.x = f.x();
        srv.request.force.y = f.y();
        srv.request.force.z = f.z();
        srv.request.duration = kPushDuration;
        last_event = push_client.call(srv) && srv.response.success
                         ? "pushed"
                         : "push failed (" + sim_node + "/push)";
        changed = true;
        break;
      }
      case TeleopActionKind::kReset: {
        legged_nmpc::ResetRobot srv;  // standing at the origin, heading 0
        last_event = reset_client.call(srv) && srv.response.success
                         ? "reset"
                         : "reset failed (" + sim_node + "/reset)";
        command.set(Eigen::Vector3d::Zero());
        changed = true;
        break;
      }
      case TeleopActionKind::kQuit:
        ros::shutdown();
        break;
      default:
        if (key == 3) ros::shutdown();  // Ctrl-C in raw mode
        break;
    }
    const Eigen::Vector3d& c = command.command();
    if (changed) {
      std::printf("\rcmd: vx %+.2f m/s  vy %+.2f m/s  wz %+.2f rad/s  gait %-16s %-24s", c.x(),
                  c.y(), c.z(), gait.c_str(), last_event.c_str());
      std::fflush(stdout);
    }
    const ros::WallTime now = ros::WallTime::now();
    if (changed || now >= next_publish) {
      geometry_msgs::Twist twist;
      twist.linear.x = c.x();
      twist.linear.y = c.y();
      twist.angular.z = c.z();
      cmd_pub.publish(twist);
      next_publish = now + ros::WallDuration(1.0 / rate);
    }
    ros::spinOnce();
  }
  std::printf("\n");
  return 0;
}
