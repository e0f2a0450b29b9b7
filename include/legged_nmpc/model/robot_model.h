#pragma once
/// @file robot_model.h
/// The kinematic tree of a floating-base legged robot with revolute joints: immutable double
/// parameters, shared by every algorithm and every (possibly AD-typed) RobotDataTpl.
///
/// Body 0 is the floating base. Body b = 1..nj is moved by joint j = b - 1, and the joints are
/// numbered in LegFrames order (leg-major, hip to foot), NOT in URDF file order. So for leg l,
/// joint k: j = 3 l + k, body 3 l + k + 1. Links attached by fixed joints are merged into the
/// moving body they hang from (inertia added, frames kept as named frames).
///
/// Coordinates (README.md "Conventions"): q = [p_WB (3), theta_WB ZYX (3), q_j (nj)],
/// v = [v_WB (3, world), omega_WB (3, world), v_j (nj)]; nq = nv = 6 + nj.

#include <Eigen/Core>
#include <string>
#include <unordered_map>
#include <vector>

#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/model/spatial.h"

namespace legged_nmpc {

/// Coordinates of the floating base at the front of q and v: q = [p_WB (3), θ_WB ZYX (3), q_j],
/// v = [v_WB (3), ω_WB (3), v_j] (README.md "Conventions").
inline constexpr int kFloatingBaseDofs = 6;

/// Index in q and v (and the row/column of M, of a Jacobian, of the centroidal momentum matrix)
/// of the joint that moves body @p body (1 .. numBodies() - 1; body 0 is the base, which has
/// no joint): the floating-base coordinates come first, then the joints in body order.
constexpr int jointIndexOfBody(int body) { return kFloatingBaseDofs + body - 1; }

/// Everything the RobotModel is built from; the URDF loader fills it, tests may build toy ones.
struct RobotModelDescription {
  /// A rigid body after fixed-joint merging. Body 0 (the base) has no joint.
  struct Body {
    std::string name;                             ///< URDF link that the joint moves
    int parent = -1;                              ///< parent body (< own index); -1 for the base
    SE3 placement;                                ///< joint frame in the parent body frame
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit joint axis, body frame
    Inertia inertia;                              ///< in the body frame (merged links included)
  };
  /// A named frame rigidly attached to a body (every URDF link becomes one).
  struct Frame {
    std::string name;
    int body = 0;   ///< body the frame is attached to
    SE3 placement;  ///< frame in the body frame
  };
  std::string source;                 ///< where it came from (URDF path), for messages
  std::vector<Body> bodies;           ///< 1 + nj, base first, joints in leg order
  std::vector<std::string> joint_names;  ///< nj, leg order
  Eigen::VectorXd q_lower, q_upper;   ///< joint position limits (nj, rad; +-inf if continuous)
  Eigen::VectorXd v_limit, effort_limit;  ///< joint velocity (rad/s) and effort (N m) limits
  std::vector<Frame> frames;
  std::vector<std::string> leg_names;
  std::vector<std::string> foot_frames;  ///< per leg, must name an entry of frames
};

/// Immutable floating-base robot model (double parameters). Build with loadRobotModel().
class RobotModel {
 public:
  /// Validates the description (tree order, joint/leg bookkeeping, foot frames); throws
  /// std::invalid_argument naming desc.source on inconsistency.
  explicit RobotModel(RobotModelDescription desc);

  int nq() const { return kFloatingBaseDofs + nj(); }
  int nv() const { return kFloatingBaseDofs + nj(); }
  int nj() const { return static_cast<int>(joint_names_.size()); }
  int numBodies() const { return static_cast<int>(bodies_.size()); }
  int numLegs() const { return static_cast<int>(leg_names_.size()); }
  /// Sum of all body masses (kg).
  double totalMass() const { return total_mass_; }
  const std::string& source() const { return source_; }

  // --- bodies (index 0 = base, b >= 1 moved by joint b - 1) ---
  int parent(int body) const { return bodies_[body].parent; }
  const std::string& bodyName(int body) const { return bodies_[body].name; }
  /// Joint frame of @p body in its parent body frame (at q_j = 0).
  const SE3& jointPlacement(int body) const { return bodies_[body].placement; }
  /// Unit joint axis of @p body in its own frame (3).
  const Eigen::Vector3d& jointAxis(int body) const { return bodies_[body].axis; }
  /// Spatial inertia of @p body in its own frame.
  const Inertia& bodyInertia(int body) const { return bodies_[body].inertia; }
  /// Mass of @p body and everything below it (kg).
  double subtreeMass(int body) const { return subtree_mass_[body]; }
  /// Rodrigues terms of the joint rotation, so that the rotation of @p body in its parent is
  /// R(q_j) = R0 + sin(q_j) RS + (1 - cos(q_j)) RC with R0 = jointPlacement(body).R,
  /// RS = R0 [axis]x, RC = R0 [axis]x^2 (3x3 each; precomputed: with an AD scalar only sin and
  /// cos carry derivatives).
  const Eigen::Matrix3d& jointRotationSin(int body) const { return rotation_sin_[body]; }
  const Eigen::Matrix3d& jointRotationCos(int body) const { return rotation_cos_[body]; }

  // --- joints (nj, leg order) ---
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  /// Index in q_j of the joint called @p name; throws std::invalid_argument if unknown.
  int jointIndex(const std::string& name) const;
  const Eigen::VectorXd& jointPositionLower() const { return q_lower_; }
  const Eigen::VectorXd& jointPositionUpper() const { return q_upper_; }
  const Eigen::VectorXd& jointVelocityLimit() const { return v_limit_; }
  const Eigen::VectorXd& jointEffortLimit() const { return effort_limit_; }

  // --- legs ---
  const std::vector<std::string>& legNames() const { return leg_names_; }
  /// Index in q_j of joint @p k (0 = HAA .. 2 = KFE) of leg @p leg: kJointsPerLeg * leg + k.
  static int legJoint(int leg, int k) { return kJointsPerLeg * leg + k; }
  /// Body carrying the foot frame of @p leg (the leg's last joint body).
  int footBody(int leg) const { return frames_[foot_frame_ids_[leg]].body; }
  /// Foot frame in its body frame.
  const SE3& footPlacement(int leg) const { return frames_[foot_frame_ids_[leg]].placement; }
  int footFrameId(int leg) const { return foot_frame_ids_[leg]; }

  // --- frames ---
  int numFrames() const { return static_cast<int>(frames_.size()); }
  bool hasFrame(const std::string& name) const { return frame_index_.count(name) > 0; }
  /// Id of the frame @p name; throws std::invalid_argument naming the frame if unknown.
  int frameId(const std::string& name) const;
  const std::string& frameName(int id) const { return frames_[id].name; }
  int frameBody(int id) const { return frames_[id].body; }
  const SE3& framePlacement(int id) const { return frames_[id].placement; }

 private:
  std::string source_;
  std::vector<RobotModelDescription::Body> bodies_;
  std::vector<std::string> joint_names_;
  Eigen::VectorXd q_lower_, q_upper_, v_limit_, effort_limit_;
  std::vector<RobotModelDescription::Frame> frames_;
  std::unordered_map<std::string, int> frame_index_;
  std::vector<std::string> leg_names_;
  std::vector<int> foot_frame_ids_;
  std::vector<double> subtree_mass_;
  std::vector<Eigen::Matrix3d> rotation_sin_, rotation_cos_;
  double total_mass_ = 0.0;
};

/// Parses @p urdf_path with urdfdom, merges fixed joints, orders the joints as in @p legs and
/// checks the leg bookkeeping. Throws std::invalid_argument naming the file (and the link,
/// joint or frame) for: a missing or malformed file, an unknown base link, a leg joint that is
/// missing or not revolute, leg joints that do not form a hip-to-foot chain from the base, a
/// missing foot frame, a movable URDF joint that belongs to no leg, a prismatic/floating joint.
/// @p legs.urdf_path is ignored: the file is @p urdf_path.
RobotModel loadRobotModel(const std::string& urdf_path, const LegFrames& legs);

/// Shorthand: loadRobotModel(legs.urdf_path, legs).
RobotModel loadRobotModel(const LegFrames& legs);

}  // namespace legged_nmpc
