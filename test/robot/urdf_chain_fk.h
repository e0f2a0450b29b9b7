/// @file urdf_chain_fk.h
/// @brief Test-only oracle: forward kinematics and composite inertia over a urdfdom link tree.
///
/// Deliberately independent of the library's model/ code (it walks urdfdom's own joint tree,
/// composing origin transforms and axis rotations link by link), so the tests can compare the
/// URDF, the MJCF and the reference description without trusting the code under test.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

namespace legged_nmpc::test {

/// Pose of a urdfdom Pose (parent -> child) as an isometry T_PC.
inline Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                  pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

/// Mass, CoM c_L and rotational inertia about the CoM I_L of a rigid body, in some frame L.
struct BodyInertia {
  double mass = 0.0;                                   ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();       ///< (3) m
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   ///< (3x3) kg m^2 about the CoM

  /// The same body expressed in frame P, given the pose T_PL of frame L in P.
  BodyInertia transformed(const Eigen::Isometry3d& T_PL) const {
    return {mass, T_PL * com, T_PL.linear() * inertia * T_PL.linear().transpose()};
  }
};

/// Inertial of a URDF link expressed in the link frame (the <inertial> origin may be rotated).
inline BodyInertia linkInertia(const urdf::Link& link) {
  if (!link.inertial) return {};
  const urdf::Inertial& in = *link.inertial;
  Eigen::Matrix3d I_C;
  I_C << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return BodyInertia{in.mass, Eigen::Vector3d::Zero(), I_C}.transformed(toIsometry(in.origin));
}

/// Composite of several bodies in a common frame (parallel-axis theorem about the joint CoM).
template <typename Range>
BodyInertia combine(const Range& bodies) {
  BodyInertia out;
  for (const BodyInertia& b : bodies) {
    out.mass += b.mass;
    out.com += b.mass * b.com;
  }
  out.com /= out.mass;
  for (const BodyInertia& b : bodies) {
    const Eigen::Vector3d d = b.com - out.com;
    out.inertia +=
        b.inertia + b.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return out;
}

/// Forward kinematics over every joint of a urdfdom model (revolute/continuous/fixed only).
class UrdfChainFk {
 public:
  /// Parses `path`; throws std::runtime_error if urdfdom rejects it.
  explicit UrdfChainFk(const std::string& path) : model_(urdf::parseURDFFile(path)) {
    if (!model_) throw std::runtime_error("urdfdom could not parse " + path);
  }

  /// The parsed model.
  const urdf::ModelInterface& model() const { return *model_; }

  /// World pose T_WL of every link, given the root (base) pose T_WB and joint positions by joint
  /// name (revolute joints missing from `q` are at 0).
  std::map<std::string, Eigen::Isometry3d> linkPoses(
      const Eigen::Isometry3d& T_WB, const std::map<std::string, double>& q) const {
    std::map<std::string, Eigen::Isometry3d> poses;
    walk(*model_->getRoot(), T_WB, q, poses);
    return poses;
  }

  /// Composite mass, CoM and inertia of the whole robot in the world frame.
  BodyInertia wholeBody(const std::map<std::string, Eigen::Isometry3d>& poses) const {
    std::vector<BodyInertia> parts;
    for (const auto& [name, link] : model_->links_) {
      if (link->inertial) parts.push_back(linkInertia(*link).transformed(poses.at(name)));
    }
    return combine(parts);
  }

 private:
  void walk(const urdf::Link& link, const Eigen::Isometry3d& T_WL,
                   const std::map<std::string, double>& q,
                   std::map<std::string, Eigen::Isometry3d>& poses) const {
    poses[link.name] = T_WL;
    for (const urdf::JointSharedPtr& joint_ptr : link.child_joints) {
      const urdf::Joint& joint = *joint_ptr;
      Eigen::Isometry3d T_WC = T_WL * toIsometry(joint.parent_to_joint_origin_transform);
      if (joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS) {
        const auto it = q.find(joint.name);
        const double angle = it == q.end() ? 0.0 : it->second;
        const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
        T_WC.linear() =
            T_WC.linear() * Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
      } else if (joint.type != urdf::Joint::FIXED) {
        throw std::runtime_error("unsupported joint type at " + joint.name);
      }
      walk(*model_->getLink(joint.child_link_name), T_WC, q, poses);
    }
  }

  urdf::ModelInterfaceSharedPtr model_;
};

}  // namespace legged_nmpc::test
