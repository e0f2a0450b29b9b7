// URDF -> RobotModel: parse with urdfdom, merge fixed joints into the moving body they hang
// from, and renumber the joints in LegFrames order.
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "legged_nmpc/model/robot_model.h"

namespace legged_nmpc {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw std::invalid_argument("URDF '" + path + "': " + message);
}

SE3 toSE3(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  return SE3(Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix(),
             Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z));
}

/// The inertia of @p link in the frame of the body it is merged into (M_body_link).
Inertia linkInertia(const urdf::Link& link, const SE3& M_body_link) {
  if (!link.inertial) return Inertia();
  const urdf::Inertial& in = *link.inertial;
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const SE3 M_link_inertial = toSE3(in.origin);
  return Inertia(in.mass, M_link_inertial.p, M_link_inertial.R * I * M_link_inertial.R.transpose())
      .se3Action(M_body_link);
}

/// A moving joint found by the traversal, before renumbering.
struct RawJoint {
  std::string name;
  std::string child_link;
  int parent_raw = 0;  ///< raw body it hangs from (0 = base, r >= 1 = raw joint r - 1)
  SE3 placement;       ///< joint frame in the parent body frame
  Eigen::Vector3d axis;
  double lower, upper, velocity, effort;
};

struct Traversal {
  std::vector<RawJoint> joints;                 // raw body r = joint r - 1
  std::vector<Inertia> inertias;                // per raw body (base first)
  std::map<std::string, std::pair<int, SE3>> link_frames;  // link -> (raw body, placement)
};

void visit(const std::string& path, const urdf::Link& link, int raw_body, const SE3& M_body_link,
           Traversal* t) {
  t->link_frames[link.name] = {raw_body, M_body_link};
  t->inertias[raw_body] = t->inertias[raw_body] + linkInertia(link, M_body_link);
  for (const auto& joint : link.child_joints) {
    const SE3 M_body_joint = M_body_link * toSE3(joint->parent_to_joint_origin_transform);
    urdf::LinkSharedPtr child_link;
    for (const auto& c : link.child_links) {
      if (c->name == joint->child_link_name) child_link = c;
    }
    if (!child_link) {
      fail(path, "joint '" + joint->name + "' names child link '" + joint->child_link_name +
                     "', which does not exist");
    }
    switch (joint->type) {
      case urdf::Joint::FIXED:
        visit(path, *child_link, raw_body, M_body_joint, t);
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        RawJoint raw;
        raw.name = joint->name;
        raw.child_link = child_link->name;
        raw.parent_raw = raw_body;
        raw.placement = M_body_joint;
        raw.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
        if (!(raw.axis.norm() > 1e-12)) fail(path, "joint '" + joint->name + "' has a zero axis");
        raw.axis.normalize();
        const double inf = std::numeric_limits<double>::infinity();
        const bool continuous = joint->type == urdf::Joint::CONTINUOUS;
        raw.lower = continuous || !joint->limits ? -inf : joint->limits->lower;
        raw.upper = continuous || !joint->limits ? inf : joint->limits->upper;
        raw.velocity = joint->limits && joint->limits->velocity > 0 ? joint->limits->velocity : inf;
        raw.effort = joint->limits && joint->limits->effort > 0 ? joint->limits->effort : inf;
        t->joints.push_back(raw);
        t->inertias.push_back(Inertia());
        visit(path, *child_link, static_cast<int>(t->joints.size()), SE3(), t);
        break;
      }
      default:
        fail(path, "joint '" + joint->name +
                       "' is neither fixed nor revolute/continuous (prismatic, planar and "
                       "floating joints are not supported)");
    }
  }
}

}  // namespace

RobotModel loadRobotModel(const LegFrames& legs) { return loadRobotModel(legs.urdf_path, legs); }

RobotModel loadRobotModel(const std::string& urdf_path, const LegFrames& legs) {
  if (!std::filesystem::is_regular_file(urdf_path)) {
    fail(urdf_path, "cannot open the file (does it exist?)");
  }
  const int num_legs = legs.numLegs();
  if (static_cast<int>(legs.leg_joints.size()) != num_legs ||
      static_cast<int>(legs.foot_frames.size()) != num_legs) {
    fail(urdf_path, "LegFrames has " + std::to_string(num_legs) + " leg names but " +
                        std::to_string(legs.leg_joints.size()) + " joint lists and " +
                        std::to_string(legs.foot_frames.size()) + " foot frames");
  }
  for (int l = 0; l < num_legs; ++l) {
    if (static_cast<int>(legs.leg_joints[l].size()) != kJointsPerLeg) {
      fail(urdf_path, "leg '" + legs.leg_names[l] + "' has " +
                          std::to_string(legs.leg_joints[l].size()) + " joints, expected " +
                          std::to_string(kJointsPerLeg) + " (HAA, HFE, KFE)");
    }
  }
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdf_path);
  if (!urdf) fail(urdf_path, "malformed URDF (urdfdom could not parse it)");
  const urdf::LinkConstSharedPtr base = urdf->getLink(legs.base_link);
  if (!base) fail(urdf_path, "base link '" + legs.base_link + "' does not exist");
  if (base->parent_joint) {
    fail(urdf_path, "base link '" + legs.base_link + "' is not the root of the tree (joint '" +
                        base->parent_joint->name + "' attaches it to '" +
                        base->parent_joint->parent_link_name + "')");
  }

  Traversal t;
  t.inertias.push_back(Inertia());
  visit(urdf_path, *base, 0, SE3(), &t);

  // Renumber: raw joint -> LegFrames index.
  std::map<std::string, int> raw_index;  // joint name -> raw body
  for (std::size_t r = 0; r < t.joints.size(); ++r) raw_index[t.joints[r].name] = int(r) + 1;
  const std::vector<std::string> joint_names = legs.jointNames();
  const int nj = static_cast<int>(joint_names.size());
  std::vector<int> body_of_raw(t.joints.size() + 1, -1);
  body_of_raw[0] = 0;
  for (int j = 0; j < nj; ++j) {
    const auto it = raw_index.find(joint_names[j]);
    if (it == raw_index.end()) {
      const urdf::JointConstSharedPtr joint = urdf->getJoint(joint_names[j]);
      fail(urdf_path, "leg '" + legs.leg_names[j / kJointsPerLeg] + "': joint '" +
                          joint_names[j] + "' " +
                          (joint ? "is not a revolute joint below base link '" + legs.base_link +
                                       "'"
                                 : std::string("does not exist")));
    }
    body_of_raw[it->second] = j + 1;
  }
  for (std::size_t r = 0; r < t.joints.size(); ++r) {
    if (body_of_raw[r + 1] < 0) {
      fail(urdf_path, "movable joint '" + t.joints[r].name +
                          "' belongs to no leg of the robot description (LegFrames)");
    }
  }
  auto moved_by = [&](int raw_body) {
    return raw_body == 0 ? "the base '" + legs.base_link + "'"
                         : "joint '" + t.joints[raw_body - 1].name + "'";
  };
  for (int l = 0; l < num_legs; ++l) {
    for (int k = 0; k < kJointsPerLeg; ++k) {
      const RawJoint& raw = t.joints[raw_index[legs.leg_joints[l][k]] - 1];
      const int expected = k == 0 ? 0 : raw_index[legs.leg_joints[l][k - 1]];
      if (raw.parent_raw != expected) {
        fail(urdf_path, "leg '" + legs.leg_names[l] + "': joint '" + raw.name +
                            "' should hang from " + moved_by(expected) +
                            " (hip-to-foot chain), but it hangs from " +
                            moved_by(raw.parent_raw));
      }
    }
    const auto foot = t.link_frames.find(legs.foot_frames[l]);
    if (foot == t.link_frames.end()) {
      fail(urdf_path, "foot frame '" + legs.foot_frames[l] + "' of leg '" + legs.leg_names[l] +
                          "' is not a link of the URDF");
    }
    const int last = raw_index[legs.leg_joints[l][kJointsPerLeg - 1]];
    if (foot->second.first != last) {
      fail(urdf_path, "foot frame '" + legs.foot_frames[l] + "' of leg '" + legs.leg_names[l] +
                          "' should move with " + moved_by(last) + ", but it moves with " +
                          moved_by(foot->second.first));
    }
  }

  RobotModelDescription desc;
  desc.source = urdf_path;
  desc.bodies.resize(nj + 1);
  desc.bodies[0].name = legs.base_link;
  desc.bodies[0].parent = -1;
  desc.bodies[0].inertia = t.inertias[0];
  desc.joint_names = joint_names;
  desc.q_lower.resize(nj);
  desc.q_upper.resize(nj);
  desc.v_limit.resize(nj);
  desc.effort_limit.resize(nj);
  for (std::size_t r = 0; r < t.joints.size(); ++r) {
    const RawJoint& raw = t.joints[r];
    const int b = body_of_raw[r + 1];
    auto& body = desc.bodies[b];
    body.name = raw.child_link;
    body.parent = body_of_raw[raw.parent_raw];
    body.placement = raw.placement;
    body.axis = raw.axis;
    body.inertia = t.inertias[r + 1];
    desc.q_lower(b - 1) = raw.lower;
    desc.q_upper(b - 1) = raw.upper;
    desc.v_limit(b - 1) = raw.velocity;
    desc.effort_limit(b - 1) = raw.effort;
  }
  for (const auto& [name, frame] : t.link_frames) {
    desc.frames.push_back({name, body_of_raw[frame.first], frame.second});
  }
  desc.leg_names = legs.leg_names;
  desc.foot_frames = legs.foot_frames;
  return RobotModel(std::move(desc));
}

}  // namespace legged_nmpc
