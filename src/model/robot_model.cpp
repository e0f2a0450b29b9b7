#include "legged_nmpc/model/robot_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "legged_nmpc/common/check.h"

namespace legged_nmpc {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& message) {
  throw std::invalid_argument("robot model '" + source + "': " + message);
}

}  // namespace

RobotModel::RobotModel(RobotModelDescription desc)
    : source_(std::move(desc.source)),
      bodies_(std::move(desc.bodies)),
      joint_names_(std::move(desc.joint_names)),
      q_lower_(std::move(desc.q_lower)),
      q_upper_(std::move(desc.q_upper)),
      v_limit_(std::move(desc.v_limit)),
      effort_limit_(std::move(desc.effort_limit)),
      frames_(std::move(desc.frames)),
      leg_names_(std::move(desc.leg_names)) {
  if (bodies_.empty()) fail(source_, "has no bodies (expected the base first)");
  if (bodies_[0].parent != -1) fail(source_, "body 0 (the base) must have parent -1");
  const int nj_expected = static_cast<int>(bodies_.size()) - 1;
  if (static_cast<int>(joint_names_.size()) != nj_expected) {
    fail(source_, std::to_string(joint_names_.size()) + " joint names for " +
                      std::to_string(nj_expected) + " moving bodies");
  }
  for (int b = 1; b < numBodies(); ++b) {
    if (bodies_[b].parent < 0 || bodies_[b].parent >= b) {
      fail(source_, "body '" + bodies_[b].name + "' has parent " +
                        std::to_string(bodies_[b].parent) + ", expected 0.." +
                        std::to_string(b - 1) + " (parents come first)");
    }
    const double n = bodies_[b].axis.norm();
    if (!(std::abs(n - 1.0) < 1e-9)) {
      fail(source_, "joint '" + joint_names_[b - 1] + "' has a non-unit axis (norm " +
                        std::to_string(n) + ")");
    }
  }
  checkSize("joint position lower limits", q_lower_.size(), nj());
  checkSize("joint position upper limits", q_upper_.size(), nj());
  checkSize("joint velocity limits", v_limit_.size(), nj());
  checkSize("joint effort limits", effort_limit_.size(), nj());

  for (int id = 0; id < numFrames(); ++id) {
    const auto& frame = frames_[id];
    if (frame.body < 0 || frame.body >= numBodies()) {
      fail(source_, "frame '" + frame.name + "' is attached to body " +
                        std::to_string(frame.body) + ", which does not exist");
    }
    if (!frame_index_.emplace(frame.name, id).second) {
      fail(source_, "frame name '" + frame.name + "' appears twice");
    }
  }

  // Leg bookkeeping: joint 3 l + k (body 3 l + k + 1) hangs from joint 3 l + k - 1, the hip
  // from the base, and the foot rides on the leg's last body.
  if (desc.foot_frames.size() != leg_names_.size()) {
    fail(source_, std::to_string(leg_names_.size()) + " legs but " +
                      std::to_string(desc.foot_frames.size()) + " foot frames");
  }
  if (nj() != kJointsPerLeg * numLegs()) {
    fail(source_, std::to_string(nj()) + " joints for " + std::to_string(numLegs()) +
                      " legs, expected " + std::to_string(kJointsPerLeg) + " per leg");
  }
  for (int leg = 0; leg < numLegs(); ++leg) {
    for (int k = 0; k < kJointsPerLeg; ++k) {
      const int b = 1 + legJoint(leg, k);
      const int expected_parent = k == 0 ? 0 : b - 1;
      if (bodies_[b].parent != expected_parent) {
        const std::string expected =
            k == 0 ? std::string("the base") : "joint '" + joint_names_[b - 2] + "'";
        fail(source_, "leg '" + leg_names_[leg] + "': joint '" + joint_names_[b - 1] +
                          "' must hang from " + expected + " (hip-to-foot chain)");
      }
    }
    const auto it = frame_index_.find(desc.foot_frames[leg]);
    if (it == frame_index_.end()) {
      fail(source_, "foot frame '" + desc.foot_frames[leg] + "' of leg '" + leg_names_[leg] +
                        "' does not exist");
    }
    const int last = 1 + legJoint(leg, kJointsPerLeg - 1);
    if (frames_[it->second].body != last) {
      fail(source_, "foot frame '" + desc.foot_frames[leg] + "' of leg '" + leg_names_[leg] +
                        "' is not carried by the leg's last joint '" + joint_names_[last - 1] +
                        "'");
    }
    foot_frame_ids_.push_back(it->second);
  }
  for (const auto& body : bodies_) total_mass_ += body.inertia.mass;
  subtree_mass_.resize(bodies_.size());
  for (int b = 0; b < numBodies(); ++b) subtree_mass_[b] = bodies_[b].inertia.mass;
  for (int b = numBodies() - 1; b > 0; --b) subtree_mass_[bodies_[b].parent] += subtree_mass_[b];
  rotation_sin_.assign(bodies_.size(), Eigen::Matrix3d::Zero());
  rotation_cos_.assign(bodies_.size(), Eigen::Matrix3d::Zero());
  for (int b = 1; b < numBodies(); ++b) {
    const Eigen::Matrix3d K = skew(bodies_[b].axis);
    rotation_sin_[b] = bodies_[b].placement.R * K;
    rotation_cos_[b] = rotation_sin_[b] * K;
  }
}

int RobotModel::jointIndex(const std::string& name) const {
  for (int j = 0; j < nj(); ++j) {
    if (joint_names_[j] == name) return j;
  }
  throw std::invalid_argument("robot model '" + source_ + "': no joint named '" + name + "'");
}

int RobotModel::frameId(const std::string& name) const {
  const auto it = frame_index_.find(name);
  if (it == frame_index_.end()) {
    throw std::invalid_argument("robot model '" + source_ + "': no frame named '" + name +
                                "' (frames are the URDF's link names)");
  }
  return it->second;
}

}  // namespace legged_nmpc
