#pragma once
/// @file state_input_layout.h
/// Layout of the optimal-control state s and input u (README.md "Conventions", paper §2.1 after eq. 4).
///
///   s ∈ R²⁴ = [ v_com (3) | L_com/m (3) | p_WB (3) | θ_WB ZYX = (yaw, pitch, roll) (3) |
///               q_j (12) ]
///   u ∈ R²⁴ = [ f_LF, f_RF, f_LH, f_RH (4×3, world frame, force of the ground ON the robot) |
///               v_j (12) ]
///
/// v_com = h_lin/m and L_com/m = h_ang/m are the centroidal momentum normalized by the total mass
/// m, so that both halves of the momentum have the unit m/s (the paper's h_com divided by m).
/// Joints are ordered leg-major (LF, RF, LH, RH) and HAA, HFE, KFE within a leg, in q_j and v_j.
/// Every component that slices s or u uses these constants; nobody hard-codes an offset.

#include <Eigen/Core>

#include "legged_nmpc/model/leg_frames.h"  // kJointsPerLeg (HAA, HFE, KFE)

namespace legged_nmpc {

/// Number of legs; leg index 0..3 = LF, RF, LH, RH.
inline constexpr int kNumLegs = 4;
/// Actuated joints in total.
inline constexpr int kNumJoints = kNumLegs * kJointsPerLeg;
/// dim s.
inline constexpr int kStateDim = 24;
/// dim u.
inline constexpr int kInputDim = 24;

/// Offsets of the blocks of s (each block has 3 entries, except q_j with 12).
namespace state_index {
inline constexpr int kComVelocity = 0;         ///< v_com = h_lin / m (m/s, world frame)
inline constexpr int kAngularMomentum = 3;     ///< L_com / m (m²/s, world frame, about the CoM)
inline constexpr int kBasePosition = 6;        ///< p_WB (m)
inline constexpr int kBaseOrientation = 9;     ///< θ = (yaw, pitch, roll), R_WB = Rz Ry Rx
inline constexpr int kJointPositions = 12;     ///< q_j (rad), 12 entries
/// Offset of the 3 joint positions of @p leg (0..3).
constexpr int jointPositions(int leg) { return kJointPositions + kJointsPerLeg * leg; }
}  // namespace state_index

/// Offsets of the blocks of u.
namespace input_index {
inline constexpr int kContactForces = 0;    ///< 4 × f_i (N, world frame), 12 entries
inline constexpr int kJointVelocities = 12;  ///< v_j (rad/s), 12 entries
/// Offset of the contact force f_i (3) of @p leg.
constexpr int contactForce(int leg) { return kContactForces + 3 * leg; }
/// Offset of the 3 joint velocities of @p leg.
constexpr int jointVelocities(int leg) { return kJointVelocities + kJointsPerLeg * leg; }
}  // namespace input_index

/// s (24).
using StateVector = Eigen::Matrix<double, kStateDim, 1>;
/// u (24).
using InputVector = Eigen::Matrix<double, kInputDim, 1>;
/// ∂f/∂s (24×24).
using StateMatrix = Eigen::Matrix<double, kStateDim, kStateDim>;
/// ∂f/∂u (24×24).
using StateInputMatrix = Eigen::Matrix<double, kStateDim, kInputDim>;
/// Jacobian of a 3-vector (foot position, foot velocity) w.r.t. s (3×24).
using Matrix3xState = Eigen::Matrix<double, 3, kStateDim>;
/// Jacobian of a 3-vector w.r.t. u (3×24).
using Matrix3xInput = Eigen::Matrix<double, 3, kInputDim>;

}  // namespace legged_nmpc
