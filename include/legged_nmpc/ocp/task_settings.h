#pragma once
/// @file task_settings.h
/// Everything that defines the locomotion optimal control problem besides the robot and the
/// gaits: horizon and time step, the tracking weights Q and R (paper eqs. 6–7, Tables 4–8 with
/// docs/method_notes.md note 3–4), the relaxed barrier (eq. 16), the friction cone (eq. 9, docs/method_notes.md note 2), which joint
/// limits are enforced, the swing planner, the command limits and the centroidal model kind.
/// Read strictly from config/anymal_c/task.yaml (loadTaskSettings); numbers from
/// docs/method_notes.md ("Reference defaults").

#include <Eigen/Core>
#include <string>

#include "legged_nmpc/ocp/dynamics/centroidal_model_kind.h"
#include "legged_nmpc/ocp/cost/friction_cone.h"
#include "legged_nmpc/ocp/cost/relaxed_barrier.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"
#include "legged_nmpc/ocp/reference/swing_trajectory_planner.h"

namespace legged_nmpc {

class ConfigNode;

/// Diagonal tracking weights, per block of s and u (state_input_layout.h). R is NOT stored as a
/// matrix here: the foot-velocity weights are mapped to joint velocities with the leg Jacobian
/// of the robot at its nominal posture (docs/method_notes.md note 4), which TrackingCost does.
struct TrackingWeights {
  Eigen::Vector3d com_velocity{15.0, 15.0, 30.0};          ///< Q on v_com (3)
  Eigen::Vector3d angular_momentum{5.0, 10.0, 10.0};       ///< Q on L_com/m (3)
  Eigen::Vector3d base_position{500.0, 500.0, 500.0};      ///< Q on p_WB (3)
  Eigen::Vector3d base_orientation{100.0, 200.0, 200.0};   ///< Q on θ ZYX (yaw, pitch, roll)
  Eigen::Matrix<double, kNumJoints, 1> joint_positions =
      Eigen::Matrix<double, kNumJoints, 1>::Constant(20.0);  ///< Q on q_j (12, leg order)
  /// Global factor of R (docs/method_notes.md note 3: 1e-3; the paper's tables omit it).
  double input_scaling = 1e-3;
  Eigen::Matrix<double, 3 * kNumLegs, 1> contact_forces =
      Eigen::Matrix<double, 3 * kNumLegs, 1>::Constant(1.0);  ///< R on f_i (12), before scaling
  Eigen::Matrix<double, 3 * kNumLegs, 1> foot_velocities =
      Eigen::Matrix<double, 3 * kNumLegs, 1>::Constant(5000.0);  ///< R on v_WF (per leg x,y,z),
                                                                 ///< before scaling
};

/// Which joint limits of the URDF become soft constraints (eq. 10 via the barrier).
struct JointLimitSettings {
  bool position = true;  ///< q_lower ≤ q_j ≤ q_upper (state)
  bool velocity = true;  ///< |v_j| ≤ v_limit (input)
};

/// Bounds on the velocity command (v_x, v_y in the heading frame, yaw rate); the reference
/// generator clamps commands to them.
struct CommandLimits {
  double max_forward_velocity = 1.0;  ///< |v_x| (m/s)
  double max_lateral_velocity = 0.5;  ///< |v_y| (m/s)
  double max_yaw_rate = 1.0;          ///< |ω_z| (rad/s)
};

/// The whole task (see the file comment). Aggregate; the defaults equal config/anymal_c/task.yaml.
struct TaskSettings {
  double horizon = 1.0;     ///< T (s)
  double time_step = 0.015; ///< dt (s); N = round(T / dt) intervals
  /// The centroidal model of the OCP, which the MPC runs (its one owner). Full: in the closed
  /// loop the single rigid body misses the swing legs' momentum (the 0.5 m/s trot pitched
  /// 0.03 rad nose-down and walked 14 % too fast); full tracks within 6 % for ~10 % more CPU.
  CentroidalModelKind centroidal_model = CentroidalModelKind::kFullCentroidal;
  TrackingWeights weights;
  RelaxedBarrierSettings barrier;        ///< μ = 0.1, δ = 5.0 (all soft constraints)
  /// Recenter every barrier about the tracking references (soft_constraints.h: a feasible
  /// reference stays a stationary point; the plain barrier pushes the stance forces up).
  bool barrier_recentering = true;
  FrictionConeSettings friction_cone;    ///< μ_c = 0.5, ε = 25 N²
  BarrierCurvature friction_cone_curvature = BarrierCurvature::kGaussNewton;  ///< eq. 23
  JointLimitSettings joint_limits;
  SwingTrajectorySettings swing;
  CommandLimits commands;

  /// Number of intervals N = round(T / dt) (67 for the defaults).
  int numIntervals() const;
  /// Throws std::invalid_argument unless T > 0, dt > 0, N ≥ 1, every weight ≥ 0 and finite,
  /// the input scaling and command limits > 0.
  void validate() const;
};

/// Reads @p path strictly (every key required, no unknown key; vectors of the right size:
/// 3 per block, 12 joint weights, 12 force and 12 foot-velocity weights). Throws ConfigError
/// naming the file and the key.
TaskSettings loadTaskSettings(const std::string& path);
/// The same from a parsed document (its root).
TaskSettings loadTaskSettings(const ConfigNode& root);

/// "srbd" → kSingleRigidBody, "full" → kFullCentroidal (also accepts "single_rigid_body" and
/// "full_centroidal"); throws std::invalid_argument otherwise.
CentroidalModelKind parseCentroidalModelKind(const std::string& name);

}  // namespace legged_nmpc
