#pragma once
/// @file estimation_types.h
/// What the state estimators read and write. The estimators see only what ANYmal C can sense:
/// an IMU on the base (gyro and accelerometer), the joint encoders (position, velocity) and the
/// joint torques it commands; no base pose, no base velocity, no foot contact sensors.
///
/// Frames: W world (z up, gravity -9.81 z), B base (URDF "base" link). The IMU frame is taken
/// to coincide with B (ANYmal C's MJCF puts the site "imu" at the base origin, axes aligned);
/// an IMU elsewhere would need its lever arm added to the accelerometer model.
/// Rotation errors and covariances use rotation vectors in the WORLD frame (right-invariant
/// convention: R_true = Exp(-xi) R_est ... see each filter for its exact error definition).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {

/// One sample of the robot's own sensors, taken at time t.
struct SensorSample {
  using Vector12 = Eigen::Matrix<double, kNumJoints, 1>;
  double t = 0.0;                                     ///< s
  bool imu_valid = true;  ///< false: no new IMU reading in this sample (dropout, lower rate)
  Eigen::Vector3d gyro_B = Eigen::Vector3d::Zero();   ///< angular velocity, base frame (rad/s)
  /// Specific force, base frame (m/s^2): acceleration minus gravity, +9.81 up at rest.
  Eigen::Vector3d accel_B = Eigen::Vector3d::Zero();
  bool encoders_valid = true;  ///< false: no new encoder reading in this sample
  Vector12 q_joints = Vector12::Zero();    ///< rad, leg order LF RF LH RH x HAA HFE KFE
  Vector12 v_joints = Vector12::Zero();    ///< rad/s
  Vector12 tau_joints = Vector12::Zero();  ///< N m, the torques applied during the last step
};

/// Leg kinematics at the encoder reading, base frame: what the filters' corrections use.
struct LegMeasurement {
  std::array<bool, kNumLegs> contact{};  ///< feet taken to be in stance (fixed in the world)
  std::array<Eigen::Vector3d, kNumLegs> p_BF{};  ///< foot position in B (m)
  /// d p_BF / d q_leg (3 x 3) per leg, for the encoder noise and the foot velocity.
  std::array<Eigen::Matrix3d, kNumLegs> J_BF{};
  /// Foot velocity relative to the base, in B: J_BF q_dot_leg (m/s).
  std::array<Eigen::Vector3d, kNumLegs> v_BF{};
};

/// The common output of a filter: base pose, twist, IMU biases and the 9 x 9 covariance of
/// [orientation (rotation vector, world frame), velocity (world), position (world)].
struct FilterState {
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();  ///< base-origin velocity, world (m/s)
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< base-origin position, world (m)
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   ///< rad/s (zero if not estimated)
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  ///< m/s^2 (zero if not estimated)
  Eigen::Matrix<double, 9, 9> covariance = Eigen::Matrix<double, 9, 9>::Identity();
};

/// Outcome of one estimator update. The control loop reads it; nothing throws.
enum class EstimatorStatus {
  kOk,                   ///< the sample was used, the estimate is valid
  kNotInitialized,       ///< no estimate yet (reset() not called)
  kRejectedNonFinite,    ///< the sample had a NaN/inf entry: ignored, the filter untouched
  kRejectedOutOfOrder,   ///< the sample's time is not after the last one: ignored
  kDiverged,             ///< covariance not positive definite / innovations out of the gate
};

/// "ok", "not_initialized", "rejected_non_finite", "rejected_out_of_order", "diverged".
inline const char* to_string(EstimatorStatus status) {
  switch (status) {
    case EstimatorStatus::kOk: return "ok";
    case EstimatorStatus::kNotInitialized: return "not_initialized";
    case EstimatorStatus::kRejectedNonFinite: return "rejected_non_finite";
    case EstimatorStatus::kRejectedOutOfOrder: return "rejected_out_of_order";
    case EstimatorStatus::kDiverged: return "diverged";
  }
  return "unknown";
}

/// True if the estimate may be used by the controllers after an update with this status
/// (a rejected sample leaves the previous, still valid estimate in place).
inline bool estimateUsable(EstimatorStatus status) {
  return status == EstimatorStatus::kOk || status == EstimatorStatus::kRejectedNonFinite ||
         status == EstimatorStatus::kRejectedOutOfOrder;
}

}  // namespace legged_nmpc
