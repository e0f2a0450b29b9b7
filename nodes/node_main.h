#pragma once
/// @file node_main.h
/// The main() shared by the node classes: ros::init, construct Node(nh, private nh), run it.
/// A construction or run error (a bad parameter, a missing or malformed config file) ends the
/// process with ROS_FATAL("<name>: <what>") and exit status 1 instead of std::terminate.

#include <ros/ros.h>

#include <exception>
#include <stdexcept>
#include <string>

namespace legged_nmpc {

/// ~pacing of the simulator and the controller nodes: true for "lockstep", false for "realtime"
/// (the default); anything else stops the node with a message naming the value.
inline bool lockstepPacing(const ros::NodeHandle& pnh) {
  const std::string pacing = pnh.param<std::string>("pacing", "realtime");
  if (pacing != "realtime" && pacing != "lockstep") {
    throw std::invalid_argument("~pacing is '" + pacing + "', expected realtime or lockstep");
  }
  return pacing == "lockstep";
}

/// Runs node class @p Node as process @p name; @p run(node) is its loop (e.g. ros::spin()).
template <typename Node, typename Run>
int runNode(int argc, char** argv, const char* name, Run run) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    Node node(nh, pnh);
    run(node);
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", name, e.what());
    return 1;
  }
  return 0;
}

/// runNode with ros::spin() as the loop (callback-driven nodes).
template <typename Node>
int runNode(int argc, char** argv, const char* name) {
  return runNode<Node>(argc, argv, name, [](Node&) { ros::spin(); });
}

}  // namespace legged_nmpc
