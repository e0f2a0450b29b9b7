#pragma once
/// @file mpc_markers.h
/// rviz markers of one MPC policy (used by the `mpc` node): planned base path (nav_msgs/Path),
/// planned foot trajectories (swing arcs), planned contact forces of the first interval as
/// arrows scaled by magnitude, friction cones at the stance feet, the CoM and its ground
/// projection, and the support polygon. All in frame "world". Every marker keeps its namespace
/// and id from message to message and is always sent (legs that are not in stance are sent
/// fully transparent), so rviz never deletes and re-creates one: no flicker.

#include <ros/time.h>

#include <geometry_msgs/Point.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Path.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <string>

#include "legged_nmpc/model/centroidal.h"
#include "legged_nmpc/model/kinematics.h"
#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/model/robot_model.h"
#include "legged_nmpc/mpc/policy.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {

/// Settings of the markers.
struct MpcMarkerSettings {
  double force_scale = 0.002;   ///< arrow length per newton (m/N)
  double cone_height = 0.15;    ///< friction cone height (m)
  double friction_coefficient = 0.5;  ///< cone half-angle atan(mu)
  double ground_height = 0.0;   ///< z of the CoM's ground projection (m)
  int cone_segments = 16;       ///< facets of a friction cone
};

/// Builds the markers of a policy (allocates its buffers once).
class MpcMarkers {
 public:
  MpcMarkers(const RobotModel& model, const MpcMarkerSettings& settings)
      : model_(model), data_(model), settings_(settings) {
    q_ = Eigen::VectorXd::Zero(model.nq());
  }

  /// Colour of leg 0..3 (LF red, RF green, LH blue, RH yellow) with alpha @p a.
  static std_msgs::ColorRGBA legColor(int leg, double a = 1.0) {
    static const std::array<std::array<float, 3>, 4> kColors = {
        {{0.9f, 0.2f, 0.2f}, {0.2f, 0.8f, 0.2f}, {0.2f, 0.4f, 0.95f}, {0.95f, 0.85f, 0.1f}}};
    std_msgs::ColorRGBA c;
    c.r = kColors[leg][0];
    c.g = kColors[leg][1];
    c.b = kColors[leg][2];
    c.a = static_cast<float>(a);
    return c;
  }

  /// Fills @p path and @p markers from @p policy (valid, with N+1 states), stamped @p stamp.
  void build(const Policy& policy, const ros::Time& stamp, nav_msgs::Path* path,
             visualization_msgs::MarkerArray* markers) {
    const int n = policy.horizon();
    path->header.stamp = stamp;
    path->header.frame_id = "world";
    path->poses.resize(static_cast<std::size_t>(n) + 1);
    markers->markers.clear();

    std::array<visualization_msgs::Marker, kNumLegs> feet;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      feet[leg] = marker("foot_trajectory", leg, visualization_msgs::Marker::LINE_STRIP, stamp);
      feet[leg].scale.x = 0.01;
      feet[leg].color = legColor(leg);
      feet[leg].points.reserve(static_cast<std::size_t>(n) + 1);
    }
    std::array<Eigen::Vector3d, kNumLegs> p_WF0;
    for (int k = 0; k <= n; ++k) {
      const StateVector& x = policy.states[static_cast<std::size_t>(k)];
      q_.head<3>() = x.segment<3>(state_index::kBasePosition);
      q_.segment<3>(3) = x.segment<3>(state_index::kBaseOrientation);
      q_.tail(kNumJoints) = x.segment<kNumJoints>(state_index::kJointPositions);
      forwardKinematics(model_, data_, q_);
      const auto& p_WF = footPositions(model_, data_);
      for (int leg = 0; leg < kNumLegs; ++leg) {
        feet[leg].points.push_back(point(p_WF[leg]));
        if (k == 0) p_WF0[leg] = p_WF[leg];
      }
      geometry_msgs::PoseStamped& pose = path->poses[static_cast<std::size_t>(k)];
      pose.header = path->header;
      pose.header.stamp = ros::Time(policy.times[static_cast<std::size_t>(k)]);
      pose.pose.position = point(q_.head<3>());
      const Eigen::Quaterniond quat = Eigen::AngleAxisd(q_(3), Eigen::Vector3d::UnitZ()) *
                                      Eigen::AngleAxisd(q_(4), Eigen::Vector3d::UnitY()) *
                                      Eigen::AngleAxisd(q_(5), Eigen::Vector3d::UnitX());
      pose.pose.orientation.w = quat.w();
      pose.pose.orientation.x = quat.x();
      pose.pose.orientation.y = quat.y();
      pose.pose.orientation.z = quat.z();
    }
    for (auto& m : feet) markers->markers.push_back(m);

    // Forces and cones of the first interval, at the planned feet of node 0.
    const ContactFlags contacts = policy.contacts.front();
    const InputVector& u = policy.inputs.front();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const bool stance = contacts.inContact(leg);
      visualization_msgs::Marker arrow =
          marker("contact_force", leg, visualization_msgs::Marker::ARROW, stamp);
      const Eigen::Vector3d f = u.segment<3>(input_index::contactForce(leg));
      arrow.points = {point(p_WF0[leg]), point(p_WF0[leg] + settings_.force_scale * f)};
      arrow.scale.x = 0.02;  // shaft diameter
      arrow.scale.y = 0.04;  // head diameter
      arrow.scale.z = 0.05;  // head length
      arrow.color = legColor(leg, stance ? 1.0 : 0.0);
      markers->markers.push_back(arrow);

      visualization_msgs::Marker cone =
          marker("friction_cone", leg, visualization_msgs::Marker::TRIANGLE_LIST, stamp);
      cone.scale.x = cone.scale.y = cone.scale.z = 1.0;
      cone.color = legColor(leg, stance ? 0.3 : 0.0);
      const double h = settings_.cone_height;
      const double r = settings_.friction_coefficient * h;
      const int segments = settings_.cone_segments;
      for (int i = 0; i < segments; ++i) {
        const double a0 = 2.0 * M_PI * i / segments;
        const double a1 = 2.0 * M_PI * (i + 1) / segments;
        cone.points.push_back(point(p_WF0[leg]));
        cone.points.push_back(
            point(p_WF0[leg] + Eigen::Vector3d(r * std::cos(a0), r * std::sin(a0), h)));
        cone.points.push_back(
            point(p_WF0[leg] + Eigen::Vector3d(r * std::cos(a1), r * std::sin(a1), h)));
      }
      markers->markers.push_back(cone);
    }

    // CoM of the planned node 0 and its ground projection.
    const StateVector& x0 = policy.states.front();
    q_.head<3>() = x0.segment<3>(state_index::kBasePosition);
    q_.segment<3>(3) = x0.segment<3>(state_index::kBaseOrientation);
    q_.tail(kNumJoints) = x0.segment<kNumJoints>(state_index::kJointPositions);
    const Eigen::Vector3d com = centerOfMass(model_, data_, q_);
    visualization_msgs::Marker com_marker =
        marker("com", 0, visualization_msgs::Marker::SPHERE, stamp);
    com_marker.pose.position = point(com);
    com_marker.scale.x = com_marker.scale.y = com_marker.scale.z = 0.05;
    com_marker.color.r = com_marker.color.g = com_marker.color.b = 0.1f;
    com_marker.color.a = 1.0f;
    markers->markers.push_back(com_marker);
    visualization_msgs::Marker projection =
        marker("com", 1, visualization_msgs::Marker::CYLINDER, stamp);
    projection.pose.position = point(Eigen::Vector3d(com.x(), com.y(), settings_.ground_height));
    projection.scale.x = projection.scale.y = 0.04;
    projection.scale.z = 0.002;
    projection.color = com_marker.color;
    markers->markers.push_back(projection);

    // Support polygon: the stance feet of interval 0, around the body (LF, RF, RH, LH).
    visualization_msgs::Marker polygon =
        marker("support_polygon", 0, visualization_msgs::Marker::LINE_STRIP, stamp);
    polygon.scale.x = 0.01;
    polygon.color.r = polygon.color.g = polygon.color.b = 0.9f;
    polygon.color.a = 1.0f;
    for (int leg : {0, 1, 3, 2}) {
      if (contacts.inContact(leg)) polygon.points.push_back(point(p_WF0[leg]));
    }
    if (polygon.points.size() > 2) polygon.points.push_back(polygon.points.front());
    if (polygon.points.size() < 2) {
      // Fewer than two stance feet: a degenerate, invisible strip keeps the id alive.
      const Eigen::Vector3d c(com.x(), com.y(), settings_.ground_height);
      polygon.points = {point(c), point(c)};
      polygon.color.a = 0.0f;
    }
    markers->markers.push_back(polygon);
  }

 private:
  static geometry_msgs::Point point(const Eigen::Vector3d& p) {
    geometry_msgs::Point out;
    out.x = p.x();
    out.y = p.y();
    out.z = p.z();
    return out;
  }

  static visualization_msgs::Marker marker(const std::string& ns, int id, int type,
                                           const ros::Time& stamp) {
    visualization_msgs::Marker m;
    m.header.stamp = stamp;
    m.header.frame_id = "world";
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.frame_locked = false;
    return m;
  }

  const RobotModel& model_;
  RobotData data_;
  MpcMarkerSettings settings_;
  Eigen::VectorXd q_;
};

}  // namespace legged_nmpc
