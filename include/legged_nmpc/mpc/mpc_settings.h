#pragma once
/// @file mpc_settings.h
/// Settings of the receding-horizon loop (Mpc, mpc.h) and of its latency model in the closed
/// loop (runner/closed_loop.h). Aggregate with documented defaults; loadMpcSettings() reads
/// config/anymal_c/mpc.yaml strictly (every key required, no unknown key).
///
/// One settings tree: the SQP of every update is MpcSettings::sqp (SqpSettings, the `sqp:`
/// section of mpc.yaml, with its line search in `sqp.line_search`), loaded by loadSqpSettings.
/// What is NOT here, to keep one source per number: the OCP (horizon, weights, command limits,
/// the centroidal model kind: task.yaml, TaskSettings — the MPC clamps commands with
/// TaskSettings::commands). The command's acceleration limit is here and not in task.yaml
/// because it shapes the command between updates (the loop steps its tracked command by the
/// time since the previous update), not the OCP itself.

#include <string>

#include "legged_nmpc/common/config.h"
#include "legged_nmpc/ocp/reference/command_ramp.h"
#include "legged_nmpc/solver/sqp_settings.h"

namespace legged_nmpc {

/// How the closed loop delays a policy between its solve and its use by the controller.
enum class LatencyMode {
  kFixed,     ///< the policy of the state at t is used from t + latency_ms (reproducible)
  kMeasured,  ///< ... from t + the measured wall time of the solve (machine dependent)
};

/// "fixed" / "measured".
const char* to_string(LatencyMode mode);
/// "fixed" → kFixed, "measured" → kMeasured; throws std::invalid_argument otherwise.
LatencyMode parseLatencyMode(const std::string& name);

/// Default MpcSettings::command_acceleration.linear (m/s², = mpc.yaml).
inline constexpr double kDefaultLinearCommandAcceleration = 2.0;
/// Default MpcSettings::command_acceleration.yaw (rad/s², = mpc.yaml).
inline constexpr double kDefaultYawCommandAcceleration = 2.0;

/// The MPC's estimate of an external force at the CoM (mpc.h, Mpc::externalForce()): integral
/// action on the CoM velocity. Defaults = mpc.yaml.
struct ExternalForceEstimate {
  /// Fraction of the force the last plan did not explain that the estimate takes per update,
  /// in [0, 1]; 0 switches the estimate off (the force stays 0).
  double gain = 0.05;
  double max_horizontal = 60.0;  ///< bound on |f_x| and |f_y| (N, ≥ 0)
  double max_vertical = 250.0;   ///< bound on |f_z| (N, ≥ 0; ~half the robot's weight)
};

/// The SQP defaults of the MPC: one real-time iteration per update on the calling thread, with
/// the feedback gains in the policy; tolerances and line search = SqpSettings' defaults.
inline SqpSettings realTimeIterationSqpSettings() {
  SqpSettings s;
  s.max_iterations = 1;
  s.num_threads = 1;
  s.use_feedback_policy = true;
  return s;
}

/// MPC loop settings (see the file comment).
struct MpcSettings {
  /// Update rate of the MPC (Hz); the closed loop solves every round(1000 / rate_hz) ms.
  double rate_hz = 100.0;
  /// The SQP of every update (`sqp:` in mpc.yaml): sqp.max_iterations iterations per update
  /// (1 = real-time iteration, paper §4: the warm start makes one Gauss-Newton step per 10 ms
  /// enough), sqp.num_threads for its per-node work (results identical for any count),
  /// sqp.use_feedback_policy = put the Riccati gains into the policy (the WBC uses them only
  /// when its use_feedback_gains is on), its tolerances and line search.
  SqpSettings sqp = realTimeIterationSqpSettings();
  /// SQP iterations of the first update, which starts from a standing guess rather than a
  /// shifted solution: it converges the plan before the first policy is used. The MPC owns one
  /// solver sized for max(sqp.max_iterations, initial_sqp_iterations).
  int initial_sqp_iterations = 10;
  /// Latency model of the closed loop (runner).
  LatencyMode latency_mode = LatencyMode::kFixed;
  /// Fixed latency (ms) with LatencyMode::kFixed: the solve time budget at 100 Hz.
  double latency_ms = 10.0;
  /// Gait the gait clock runs at construction (standing until the first request).
  std::string initial_gait = "stance";
  /// Minimum lead time of a gait switch (s): a gait requested at t starts at the first cycle
  /// boundary of the running gait at or after t + gait_switch_lead_time (gait_schedule.h), so
  /// every switch is in the plan's horizon for at least this long before it happens. Without
  /// a lead, a request that lands on a cycle boundary switches at once and the real-time
  /// iteration meets the new contacts unprepared: dynamic_walk → pace with 0 s notice dipped
  /// the base 6 cm (min height 0.523 m, roll 0.163 rad); with exactly 0.05 / 0.10 / 0.15 /
  /// 0.20 s notice the pace phase bottomed at 0.549 / 0.582 / 0.586 / 0.586 m with roll
  /// 0.134 / 0.107 / 0.095 / 0.095 rad (gait_tour, every request moved to exactly that notice).
  /// 0.3 s is twice the 0.15 s (15 updates at 100 Hz) from which the switch no longer shows,
  /// and delays a reaction by at most 0.3 s plus one cycle of the running gait.
  double gait_switch_lead_time = 0.3;
  /// Acceleration limits of the command the MPC tracks (command_ramp.h): at every update the
  /// tracked command moves toward the requested (clamped) one by at most linear · Δt on
  /// (v_x, v_y) (as a 2-vector, m/s²) and yaw · Δt on ω_z (rad/s²), Δt the time since the
  /// previous update, and the reference over the horizon continues that ramp. Both must be
  /// > 0; +∞ (not expressible in mpc.yaml, whose numbers are finite) is the step of before.
  /// Without the limit a full-speed reversal of v_x and ω_z together (1 m/s, 1 rad/s → −1, −1;
  /// trot_reverse_turn.yaml) fell 0.56 s after the request, and of all three (with v_y 0.5 m/s,
  /// trot_reverse_all.yaml) 0.59 s after. Sweep (linear × yaw ∈ {1, 2, 3, 4, 6, ∞}, and linear
  /// 1.5, 5 at yaw 2): the linear limit decides; with linear ≤ 4 both reversals stayed up for
  /// every yaw limit (and with 5 at yaw 2), with 6 at least one fell for every yaw limit; the
  /// yaw limit only shaded the dip (higher helped the v_x reversal, hurt a v_y, ω_z reversal at
  /// 1 m/s). linear = 2 is
  /// 2.5–3x below the fall edge, dips the base at most 1 cm in both reversals (min 0.571 m,
  /// nominal 0.581) and reaches 1 m/s from rest in 0.5 s, well within the 1.5 s settle time of
  /// the acceptance scenarios (their mean velocities unchanged to 0.001 m/s); yaw = 2 reverses
  /// a full yaw rate in the same 1 s (1 rad/s² cost 0.4 cm less dip for twice that time).
  CommandAcceleration command_acceleration{kDefaultLinearCommandAcceleration,
                                           kDefaultYawCommandAcceleration};
  /// The external-force estimate. gain 0.05 (τ ≈ 0.2 s at 100 Hz) was chosen from a sweep: it
  /// keeps a +15 / +20 kg payload up (without it +15 kg fell at 4.0 s), takes the 3–6 %
  /// steady-state velocity deficit away (trot_forward 0.479 → 0.503 m/s) and leaves every
  /// acceptance scenario standing; 0.1 behaves the same.
  ExternalForceEstimate external_force_estimate;

  /// Control steps of length @p dt (s) between two MPC updates: round(1 / (rate_hz dt)), at
  /// least 1. The one definition of the MPC period (closed loop, ROS nodes).
  long periodSteps(double dt) const;
  /// Throws std::invalid_argument naming the first field out of range (rate_hz in (0, 1000],
  /// sqp valid (SqpSettings::validate), initial_sqp_iterations >= 1, latency_ms >= 0 and
  /// finite, initial_gait not empty, gait_switch_lead_time >= 0 and finite,
  /// command_acceleration.linear and .yaw > 0, external_force_estimate.gain in [0, 1] and its
  /// bounds >= 0 and finite).
  void validate() const;
};

/// Reads every MpcSettings field from the map @p node (keys = field names; sqp a map read by
/// loadSqpSettings, every SqpSettings key required; latency_mode "fixed" or "measured", command_acceleration a map {linear, yaw} of
/// finite numbers > 0: 0 is an error, not "off"). Missing, unknown or malformed keys throw
/// ConfigError naming the file and the key.
MpcSettings loadMpcSettings(const ConfigNode& node);
/// loadMpcSettings(ConfigNode::loadFile(path)).
MpcSettings loadMpcSettings(const std::string& path);

}  // namespace legged_nmpc
