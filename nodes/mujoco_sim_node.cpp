/// @file mujoco_sim_node.cpp
/// ROS node `mujoco_sim`: a thin shell around legged_nmpc::MujocoSim (the simulator of the
/// scenario runner). It owns the simulated time and publishes it on /clock; the other nodes run
/// with use_sim_time.
///
/// Publishes (every step): /clock; sensors (legged_nmpc/SensorData: what the robot senses, IMU,
/// joint encoders and drive torques, through the sensor model with ~sensor_noise), which the
/// controllers' state estimator (in the wbc node) runs on; ground_truth (legged_nmpc/RobotState:
/// the true q, v in the project's coordinates, the torque used and where it came from, the true
/// contacts), for tools, tests and the estimator's one-time initialisation only. At
/// ~publish_rate: joint_states (sensor_msgs/JointState, encoders), imu (sensor_msgs/Imu), odom
/// (nav_msgs/Odometry, ground truth, world -> base_ground_truth), foot_contacts
/// (legged_nmpc/FootContacts, ground truth) and the tf world -> base_ground_truth (the tf
/// world -> base is the estimate's, from the wbc node).
/// Subscribes: joint_torques (legged_nmpc/JointTorqueCommand).
/// Services: ~reset (legged_nmpc/ResetRobot), ~push (legged_nmpc/ApplyPush).
///
/// Pacing (~pacing):
///  * realtime: one step per millisecond of wall time; each step applies the latest command if
///    it is finite, has 12 efforts and is at most ~torque_timeout old (sim time), otherwise the
///    joints are damped (tau = -~damping v_j) and a throttled error says why. The clock starts
///    with the first command (and again after ~reset): until then the state is held and
///    republished like in lockstep, so the robot does not sag under damping alone while the
///    controllers start up (it went down to 0.44 m of 0.59 m in the demo).
///  * lockstep: the sim advances only once a command stamped with the CURRENT sim time arrived
///    (a controller answers every state it receives), so a run does not depend on wall-clock
///    timing. A rejected (NaN, wrong size) command counts as an answer and is damped. While it
///    waits the node republishes the current state (~lockstep_republish_period, wall s) so that a
///    controller that subscribed late still gets it.
///
/// Parameters (private): scene (MJCF, default urdf/scene.xml of the package), robot_yaml
/// (standing posture, default config/anymal_c/robot.yaml), pacing (realtime), torque_timeout
/// (0.02 s), damping (5 N m s/rad), publish_rate (100 Hz), floor_friction (0.8), sensor_noise
/// (false: the sensors report the truth), sensors_yaml (the sensor model used with sensor_noise,
/// default config/anymal_c/sensors.yaml of the package), sensor_noise_scale (1: multiplies every
/// error of the model), noise_seed (1), actuation_delay_steps (0), x, y, yaw (initial pose; 0).

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/transform_broadcaster.h>

#include <legged_nmpc/ApplyPush.h>
#include <legged_nmpc/FootContacts.h>
#include <legged_nmpc/JointTorqueCommand.h>
#include <legged_nmpc/ResetRobot.h>
#include <legged_nmpc/RobotState.h>
#include <legged_nmpc/SensorData.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <exception>
#include <string>
#include <vector>

#include "conversions.h"
#include "node_main.h"
#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/sim/mujoco_sim.h"

namespace legged_nmpc {
namespace {

using Vector12 = Eigen::Matrix<double, 12, 1>;

class MujocoSimNode {
 public:
  MujocoSimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh) {
    const std::string source_dir = LEGGED_NMPC_SOURCE_DIR;
    std::string scene = pnh.param<std::string>("scene", source_dir + "/urdf/scene.xml");
    const std::string robot_yaml =
        pnh.param<std::string>("robot_yaml", source_dir + "/config/anymal_c/robot.yaml");
    lockstep_ = lockstepPacing(pnh);
    // 20 ms: two MPC periods of slack for a wbc that is briefly starved on a loaded machine.
    torque_timeout_ = pnh.param("torque_timeout", 0.02);
    damping_ = pnh.param("damping", 5.0);
    const double publish_rate = pnh.param("publish_rate", 100.0);
    republish_period_ = pnh.param("lockstep_republish_period", 0.1);
    x0_ = pnh.param("x", 0.0);
    y0_ = pnh.param("y", 0.0);
    yaw0_ = pnh.param("yaw", 0.0);
    const int noise_seed = pnh.param("noise_seed", 1);
    // A bad value would misbehave quietly (publish_rate 0: a state every ~2^31 steps; a
    // negative seed wraps to a huge one): refuse it, naming the parameter.
    auto require = [](bool ok, const std::string& what) {
      if (!ok) throw std::invalid_argument("mujoco_sim: ~" + what);
    };
    require(torque_timeout_ > 0.0 && std::isfinite(torque_timeout_),
            "torque_timeout must be > 0 s, got " + std::to_string(torque_timeout_));
    require(damping_ >= 0.0 && std::isfinite(damping_),
            "damping must be >= 0, got " + std::to_string(damping_));
    require(publish_rate > 0.0 && std::isfinite(publish_rate),
            "publish_rate must be > 0 Hz, got " + std::to_string(publish_rate));
    require(republish_period_ > 0.0 && std::isfinite(republish_period_),
            "lockstep_republish_period must be > 0 s, got " + std::to_string(republish_period_));
    require(std::isfinite(x0_) && std::isfinite(y0_) && std::isfinite(yaw0_),
            "x, y and yaw must be finite");
    require(noise_seed >= 0, "noise_seed must be >= 0, got " + std::to_string(noise_seed));

    SimSettings settings;
    settings.floor_friction = pnh.param("floor_friction", settings.floor_friction);
    settings.sensor_noise = pnh.param("sensor_noise", settings.sensor_noise);
    const std::string sensors_yaml =
        pnh.param<std::string>("sensors_yaml", source_dir + "/config/anymal_c/sensors.yaml");
    const double noise_scale = pnh.param("sensor_noise_scale", 1.0);
    require(noise_scale >= 0.0 && std::isfinite(noise_scale),
            "sensor_noise_scale must be >= 0, got " + std::to_string(noise_scale));
    if (settings.sensor_noise) {
      settings.noise = loadSensorModel(sensors_yaml);
      settings.noise.scale = noise_scale;
    }
    settings.noise_seed = static_cast<std::uint64_t>(noise_seed);
    settings.actuation_delay_steps =
        pnh.param("actuation_delay_steps", settings.actuation_delay_steps);
    sim_ = std::make_unique<MujocoSim>(scene, settings);
    q_stand_ = loadLegFrames(robot_yaml).default_joint_positions;
    sim_->resetStanding(q_stand_, x0_, y0_, yaw0_);
    publish_every_ = static_cast<int>(
        std::clamp(std::round(1.0 / (publish_rate * sim_->timestep())), 1.0, 1e9));

    joint_names_ = ros_conversions::jointNames();
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    state_pub_ = nh.advertise<RobotState>("ground_truth", 10);
    sensors_pub_ = nh.advertise<SensorData>("sensors", 10);
    joint_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
    imu_pub_ = nh.advertise<sensor_msgs::Imu>("imu", 10);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 10);
    contact_pub_ = nh.advertise<FootContacts>("foot_contacts", 10);
    torque_sub_ = nh.subscribe("joint_torques", 10, &MujocoSimNode::onTorques, this,
                               ros::TransportHints().tcpNoDelay());
    reset_srv_ = pnh.advertiseService("reset", &MujocoSimNode::onReset, this);
    push_srv_ = pnh.advertiseService("push", &MujocoSimNode::onPush, this);

    joint_msg_.name = joint_names_;
    joint_msg_.position.resize(12);
    joint_msg_.velocity.resize(12);
    joint_msg_.effort.resize(12);
    contact_msg_.header.frame_id = "world";
    for (const char* leg : kLegNames) contact_msg_.foot.push_back(std::string(leg) + "_FOOT");
    contact_msg_.in_contact.resize(4);
    contact_msg_.force.resize(4);
    sensors_msg_.header.frame_id = "base";
    ROS_INFO("mujoco_sim: %s, %s pacing, dt %.4f s, torque timeout %.3f s, sensor noise %s",
             scene.c_str(), lockstep_ ? "lockstep" : "realtime", sim_->timestep(), torque_timeout_,
             settings.sensor_noise ? ("on (" + sensors_yaml + ", scale " +
                                      std::to_string(noise_scale) + ")").c_str()
                                   : "off");
  }

  /// Runs until shutdown.
  void run() {
    publishState();
    ros::WallTime next = ros::WallTime::now();
    ros::WallTime last_publish = next;
    const ros::WallDuration dt(sim_->timestep());
    while (ros::ok()) {
      if (lockstep_) {
        if (!holdUntil([this] { return answered_; }, &last_publish)) break;  // the answer
      } else {
        if (!have_command_) {
          // Real time starts with the first command (and again after ~reset).
          if (!holdUntil([this] { return have_command_; }, &last_publish)) break;
          next = ros::WallTime::now();
        }
        ros::getGlobalCallbackQueue()->callAvailable();
        if (!have_command_) continue;  // a ~reset just now: hold until the next command
      }
      stepOnce();
      publishState();
      last_publish = ros::WallTime::now();
      if (!lockstep_) {
        next += dt;
        const ros::WallTime now = ros::WallTime::now();
        if (next > now) {
          (next - now).sleep();
        } else if ((now - next).toSec() > 0.1) {
          next = now;  // far behind (debugger, overloaded machine): do not try to catch up
        }
      }
    }
  }

 private:
  ros::Time stamp() const { return ros::Time(time_offset_ + sim_->time()); }

  // Serves callbacks until ready() holds, republishing the waiting state every
  // ~lockstep_republish_period (a controller that subscribed late still gets it). False on
  // shutdown.
  template <typename Ready>
  bool holdUntil(Ready ready, ros::WallTime* last_publish) {
    while (ros::ok() && !ready()) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.0005));
      const ros::WallTime now = ros::WallTime::now();
      if (!ready() && (now - *last_publish).toSec() > republish_period_) {
        publishState();
        *last_publish = now;
      }
    }
    return ros::ok();
  }

  void onTorques(const JointTorqueCommand::ConstPtr& msg) {
    if (lockstep_ && msg->header.stamp != stamp()) return;  // answer to an older state
    // Real time: a command computed for a state before the last ~reset must not restart the
    // clock on the reset robot.
    if (!lockstep_ && msg->header.stamp < reset_stamp_) return;
    const std::string error = ros_conversions::torquesFromMsg(*msg, joint_names_, &tau_command_);
    if (!error.empty()) {
      ROS_ERROR_THROTTLE(1.0, "mujoco_sim: torque command rejected (%s): damping the joints",
                         error.c_str());
      command_state_ = RobotState::TORQUE_DAMPING_REJECTED;
    } else {
      command_state_ = RobotState::TORQUE_COMMAND;
      command_stamp_ = msg->header.stamp;
    }
    have_command_ = true;
    answered_ = true;
  }

  bool onReset(ResetRobot::Request& req, ResetRobot::Response& res) {
    if (!std::isfinite(req.x) || !std::isfinite(req.y) || !std::isfinite(req.yaw)) {
      res.success = false;
      res.message = "x, y and yaw must be finite";
      return true;
    }
    // MujocoSim restarts at t = 0; the ROS clock must never jump back.
    time_offset_ += sim_->time() + sim_->timestep();
    sim_->resetStanding(q_stand_, req.x, req.y, req.yaw);
    ++sim_resets_;
    reset_stamp_ = stamp();
    have_command_ = false;
    command_state_ = RobotState::TORQUE_DAMPING_NO_COMMAND;
    answered_ = false;
    publishState();
    res.success = true;
    res.message = "reset standing at t = " + std::to_string(stamp().toSec()) + " s";
    ROS_INFO("mujoco_sim: %s", res.message.c_str());
    return true;
  }

  bool onPush(ApplyPush::Request& req, ApplyPush::Response& res) {
    try {
      sim_->applyPush(Eigen::Vector3d(req.force.x, req.force.y, req.force.z),
                      Eigen::Vector3d(req.torque.x, req.torque.y, req.torque.z), req.duration);
      res.success = true;
      res.message = "push applied for " + std::to_string(sim_->pushStepsRemaining()) + " steps";
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
    }
    return true;
  }

  // Chooses the torque of this step (command or damping) and steps the simulator.
  void stepOnce() {
    std::uint8_t source = command_state_;
    if (!have_command_) {
      source = RobotState::TORQUE_DAMPING_NO_COMMAND;
    } else if (source == RobotState::TORQUE_COMMAND && !lockstep_ &&
               (stamp() - command_stamp_).toSec() > torque_timeout_) {
      source = RobotState::TORQUE_DAMPING_STALE;
      ROS_ERROR_THROTTLE(1.0,
                         "mujoco_sim: the latest torque command is %.3f s old (timeout %.3f s): "
                         "damping the joints",
                         (stamp() - command_stamp_).toSec(), torque_timeout_);
    }
    if (source == RobotState::TORQUE_COMMAND) {
      tau_ = tau_command_;
    } else {
      tau_ = -damping_ * sim_->jointVelocities();
    }
    torque_source_ = source;
    const double t_before = sim_->time();
    const SimStatus status = sim_->step(tau_);
    if (status == SimStatus::kUnstable) {
      // MuJoCo restarted from t = 0 (and stepped once): the ROS clock must go on by one step
      // and never jump back, or every node that orders its inputs by time would ignore the
      // rest of the run.
      time_offset_ += t_before + sim_->timestep() - sim_->time();
      ROS_ERROR_THROTTLE(1.0, "mujoco_sim: MuJoCo reported an unstable simulation and reset it "
                              "(at t = %.3f s)", stamp().toSec());
    }
    answered_ = false;
    ++steps_;
  }

  void publishState() {
    const ros::Time t = stamp();
    rosgraph_msgs::Clock clock;
    clock.clock = t;
    clock_pub_.publish(clock);

    const SimState& s = sim_->state();
    const SimContacts& contacts = sim_->contacts();
    state_msg_.header.stamp = t;
    state_msg_.header.frame_id = "world";
    for (int i = 0; i < 18; ++i) {
      state_msg_.q[i] = s.q(i);
      state_msg_.v[i] = s.v(i);
    }
    for (int i = 0; i < 12; ++i) state_msg_.tau[i] = tau_(i);
    state_msg_.torque_source = torque_source_;
    for (int leg = 0; leg < 4; ++leg) state_msg_.foot_contact[leg] = contacts.foot_in_contact[leg];
    state_msg_.non_foot_contacts = contacts.non_foot_contacts;
    // The truth first: the wbc initialises its estimator from the ground truth of the first
    // sample's time (it waits for it if the sensors arrive first).
    state_pub_.publish(state_msg_);

    const SimSensors& sensors = sim_->sensors();
    sensors_msg_.header.stamp = t;
    sensors_msg_.gyro.x = sensors.imu.omega_I.x();
    sensors_msg_.gyro.y = sensors.imu.omega_I.y();
    sensors_msg_.gyro.z = sensors.imu.omega_I.z();
    sensors_msg_.accel.x = sensors.imu.acc_I.x();
    sensors_msg_.accel.y = sensors.imu.acc_I.y();
    sensors_msg_.accel.z = sensors.imu.acc_I.z();
    sensors_msg_.imu_new = sensors.imu_new;
    for (int i = 0; i < 12; ++i) {
      sensors_msg_.q_joints[i] = sensors.q_joints(i);
      sensors_msg_.v_joints[i] = sensors.v_joints(i);
      sensors_msg_.tau_joints[i] = sensors.tau_joints(i);
    }
    sensors_msg_.torque_source = torque_source_;
    sensors_msg_.sim_resets = sim_resets_;
    sensors_pub_.publish(sensors_msg_);

    if (steps_ % publish_every_ != 0 && steps_ != 0) return;
    const SimBaseState& base = sim_->base();
    joint_msg_.header.stamp = t;
    for (int i = 0; i < 12; ++i) {
      joint_msg_.position[i] = sensors.q_joints(i);
      joint_msg_.velocity[i] = sensors.v_joints(i);
      joint_msg_.effort[i] = sim_->appliedTorques()(i);
    }
    joint_pub_.publish(joint_msg_);

    sensor_msgs::Imu imu;
    imu.header.stamp = t;
    imu.header.frame_id = "base";
    imu.orientation.w = sensors.imu.quat_WI.w();
    imu.orientation.x = sensors.imu.quat_WI.x();
    imu.orientation.y = sensors.imu.quat_WI.y();
    imu.orientation.z = sensors.imu.quat_WI.z();
    imu.angular_velocity.x = sensors.imu.omega_I.x();
    imu.angular_velocity.y = sensors.imu.omega_I.y();
    imu.angular_velocity.z = sensors.imu.omega_I.z();
    imu.linear_acceleration.x = sensors.imu.acc_I.x();
    imu.linear_acceleration.y = sensors.imu.acc_I.y();
    imu.linear_acceleration.z = sensors.imu.acc_I.z();
    imu_pub_.publish(imu);

    // Ground truth. nav_msgs/Odometry's twist is in the child frame (base).
    nav_msgs::Odometry odom;
    odom.header.stamp = t;
    odom.header.frame_id = "world";
    odom.child_frame_id = "base_ground_truth";
    odom.pose.pose.position.x = base.p_WB.x();
    odom.pose.pose.position.y = base.p_WB.y();
    odom.pose.pose.position.z = base.p_WB.z();
    odom.pose.pose.orientation.w = base.quat_WB.w();
    odom.pose.pose.orientation.x = base.quat_WB.x();
    odom.pose.pose.orientation.y = base.quat_WB.y();
    odom.pose.pose.orientation.z = base.quat_WB.z();
    const Eigen::Vector3d v_B = base.quat_WB.conjugate() * base.v_WB;
    odom.twist.twist.linear.x = v_B.x();
    odom.twist.twist.linear.y = v_B.y();
    odom.twist.twist.linear.z = v_B.z();
    odom.twist.twist.angular.x = base.omega_WB_B.x();
    odom.twist.twist.angular.y = base.omega_WB_B.y();
    odom.twist.twist.angular.z = base.omega_WB_B.z();
    odom_pub_.publish(odom);

    geometry_msgs::TransformStamped tf;
    tf.header = odom.header;
    tf.child_frame_id = "base_ground_truth";
    tf.transform.translation.x = base.p_WB.x();
    tf.transform.translation.y = base.p_WB.y();
    tf.transform.translation.z = base.p_WB.z();
    tf.transform.rotation = odom.pose.pose.orientation;
    tf_broadcaster_.sendTransform(tf);

    contact_msg_.header.stamp = t;
    for (int leg = 0; leg < 4; ++leg) {
      contact_msg_.in_contact[leg] = contacts.foot_in_contact[leg];
      contact_msg_.force[leg].x = contacts.f_W[leg].x();
      contact_msg_.force[leg].y = contacts.f_W[leg].y();
      contact_msg_.force[leg].z = contacts.f_W[leg].z();
    }
    contact_pub_.publish(contact_msg_);
  }

  ros::NodeHandle nh_;
  std::unique_ptr<MujocoSim> sim_;
  Eigen::VectorXd q_stand_;
  std::vector<std::string> joint_names_;
  bool lockstep_ = false;
  double torque_timeout_ = 0.02;
  double damping_ = 5.0;
  double republish_period_ = 0.1;
  double x0_ = 0.0, y0_ = 0.0, yaw0_ = 0.0;
  int publish_every_ = 10;
  double time_offset_ = 0.0;
  ros::Time reset_stamp_;  // stamp of the state after the last ~reset (0 before any)
  long steps_ = 0;
  std::uint32_t sim_resets_ = 0;

  // Latest command.
  bool have_command_ = false;
  bool answered_ = false;
  std::uint8_t command_state_ = RobotState::TORQUE_DAMPING_NO_COMMAND;
  ros::Time command_stamp_;
  Vector12 tau_command_ = Vector12::Zero();
  Vector12 tau_ = Vector12::Zero();
  std::uint8_t torque_source_ = RobotState::TORQUE_DAMPING_NO_COMMAND;

  ros::Publisher clock_pub_, state_pub_, sensors_pub_, joint_pub_, imu_pub_, odom_pub_, contact_pub_;
  ros::Subscriber torque_sub_;
  ros::ServiceServer reset_srv_, push_srv_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  RobotState state_msg_;
  SensorData sensors_msg_;
  sensor_msgs::JointState joint_msg_;
  FootContacts contact_msg_;
};

}  // namespace
}  // namespace legged_nmpc

int main(int argc, char** argv) {
  using legged_nmpc::MujocoSimNode;
  return legged_nmpc::runNode<MujocoSimNode>(argc, argv, "mujoco_sim",
                                             [](MujocoSimNode& node) { node.run(); });
}
