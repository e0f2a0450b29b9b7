/// @file teleop_keyboard.cpp
/// ROS node `teleop_keyboard`: drives the robot from a terminal (Debian ships no teleop
/// package). Run it in its own terminal: `rosrun legged_nmpc teleop_keyboard`.
///
/// Keys: w / up arrow: forward +, s / down arrow: forward -, a: left +, d: right +,
/// q / left arrow: turn left (yaw rate +), e / right arrow: turn right, space: stop (all zero),
/// 1..9, 0: gaits (in the order of gaits.yaml, 0 = the tenth), x or Ctrl-C: quit.
/// Publishes cmd_vel (geometry_msgs/Twist: linear.x, linear.y, angular.z) at ~rate (10 Hz) and
/// `gait` (std_msgs/String) on a gait key; prints the current command.
///
/// Parameters (private): step_linear (0.1 m/s), step_angular (0.1 rad/s), max_linear (1.0 m/s),
/// max_angular (1.0 rad/s), rate (10 Hz), gaits_yaml (config/anymal_c/gaits.yaml).

#include <ros/ros.h>

#include <geometry_msgs/Twist.h>
#include <std_msgs/String.h>

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "legged_nmpc/ocp/gait.h"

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

/// Reads one key within @p timeout_ms (0 if none). The arrow keys (ESC [ A..D) are returned as
/// the letters with the same meaning: up = w, down = s, right = e, left = q.
int readKey(int timeout_ms) {
  pollfd fd{STDIN_FILENO, POLLIN, 0};
  if (poll(&fd, 1, timeout_ms) <= 0) return 0;
  unsigned char c = 0;
  if (read(STDIN_FILENO, &c, 1) != 1) return 0;
  if (c != 27) return c;
  unsigned char seq[2] = {0, 0};
  if (poll(&fd, 1, 10) <= 0 || read(STDIN_FILENO, &seq[0], 1) != 1) return 27;
  if (poll(&fd, 1, 10) <= 0 || read(STDIN_FILENO, &seq[1], 1) != 1) return 27;
  if (seq[0] != '[') return 27;
  switch (seq[1]) {
    case 'A': return 'w';
    case 'B': return 's';
    case 'C': return 'e';
    case 'D': return 'q';
    default: return 27;
  }
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "teleop_keyboard");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const double step_linear = pnh.param("step_linear", 0.1);
  const double step_angular = pnh.param("step_angular", 0.1);
  const double max_linear = pnh.param("max_linear", 1.0);
  const double max_angular = pnh.param("max_angular", 1.0);
  const double rate = pnh.param("rate", 10.0);
  const std::string gaits_yaml = pnh.param<std::string>(
      "gaits_yaml", std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/gaits.yaml");
  std::vector<std::string> gaits;
  try {
    gaits = legged_nmpc::loadGaitLibrary(gaits_yaml).names();
  } catch (const std::exception& e) {
    ROS_FATAL("teleop_keyboard: %s", e.what());
    return 1;
  }
  ros::Publisher cmd_pub = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  ros::Publisher gait_pub = nh.advertise<std_msgs::String>("gait", 1, true);

  RawTerminal terminal;
  if (!terminal.active()) {
    ROS_FATAL("teleop_keyboard: stdin is not a terminal (start it with rosrun in a terminal, or "
              "launch-prefix=\"xterm -e\")");
    return 1;
  }
  std::printf("teleop_keyboard: w/s or up/down = forward/back, a/d = left/right, q/e or "
              "left/right = turn, space = stop, x = quit\n  gaits:");
  for (std::size_t i = 0; i < gaits.size() && i < 10; ++i) {
    std::printf(" %zu=%s", (i + 1) % 10, gaits[i].c_str());
  }
  std::printf("\n");

  double vx = 0.0, vy = 0.0, wz = 0.0;
  std::string gait = "(unchanged)";
  ros::WallTime next_publish = ros::WallTime::now();
  const auto clampLinear = [&](double v) { return std::clamp(v, -max_linear, max_linear); };
  const auto clampAngular = [&](double v) { return std::clamp(v, -max_angular, max_angular); };
  while (ros::ok()) {
    const int key = readKey(20);
    bool changed = key != 0;
    switch (key) {
      case 'w': case 'W': vx = clampLinear(vx + step_linear); break;
      case 's': case 'S': vx = clampLinear(vx - step_linear); break;
      case 'a': case 'A': vy = clampLinear(vy + step_linear); break;
      case 'd': case 'D': vy = clampLinear(vy - step_linear); break;
      case 'q': case 'Q': wz = clampAngular(wz + step_angular); break;
      case 'e': case 'E': wz = clampAngular(wz - step_angular); break;
      case ' ': vx = vy = wz = 0.0; break;
      case 'x': case 'X': case 3: ros::shutdown(); break;
      default:
        if (key >= '0' && key <= '9') {
          const std::size_t index = key == '0' ? 9 : static_cast<std::size_t>(key - '1');
          if (index < gaits.size()) {
            gait = gaits[index];
            std_msgs::String msg;
            msg.data = gait;
            gait_pub.publish(msg);
          }
        } else {
          changed = false;
        }
    }
    if (changed) {
      std::printf("\rcmd: vx %+.2f m/s  vy %+.2f m/s  wz %+.2f rad/s  gait %-16s", vx, vy, wz,
                  gait.c_str());
      std::fflush(stdout);
    }
    const ros::WallTime now = ros::WallTime::now();
    if (changed || now >= next_publish) {
      geometry_msgs::Twist twist;
      twist.linear.x = vx;
      twist.linear.y = vy;
      twist.angular.z = wz;
      cmd_pub.publish(twist);
      next_publish = now + ros::WallDuration(1.0 / rate);
    }
    ros::spinOnce();
  }
  std::printf("\n");
  return 0;
}
