#pragma once
/// @file mpc_settings.h
/// Settings of the receding-horizon loop (Mpc, mpc.h) and of its latency model in the closed
/// loop (runner/closed_loop.h). Aggregate with documented defaults; loadMpcSettings() reads
/// config/anymal_c/mpc.yaml strictly (every key required, no unknown key).
///
/// What is NOT here, to keep one source per number: the OCP (horizon, weights, command limits:
/// task.yaml, TaskSettings — the MPC clamps commands with TaskSettings::commands) and the SQP
/// tolerances (SqpSettings defaults, paper Table 3 / ERRATA 9).

#include <string>

#include "legged_nmpc/common/config.h"
#include "legged_nmpc/ocp/centroidal_dynamics.h"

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

/// MPC loop settings (see the file comment).
struct MpcSettings {
  /// Update rate of the MPC (Hz); the closed loop solves every round(1000 / rate_hz) ms.
  double rate_hz = 100.0;
  /// SQP iterations per update: 1 = real-time iteration (paper §4; the warm start makes one
  /// Gauss-Newton step per 10 ms enough).
  int sqp_iterations = 1;
  /// SQP iterations of the first update, which starts from a standing guess rather than a
  /// shifted solution: it converges the plan before the first policy is used.
  int initial_sqp_iterations = 10;
  /// Threads of the SQP's per-node work (1 = the calling thread only; results identical).
  int num_threads = 1;
  /// Centroidal model of the OCP (overrides TaskSettings::centroidal_model). Full, because in
  /// the closed loop the single rigid body misses the swing legs' momentum: trotting at
  /// 0.5 m/s it pitched 0.03 rad nose-down on average and walked 14 % too fast; the full model
  /// tracks within 6 % and costs about 10 % more CPU per update.
  CentroidalModelKind dynamics = CentroidalModelKind::kFullCentroidal;
  /// Return the Riccati feedback gains in the policy (the WBC uses them only when its
  /// use_feedback_gains is on).
  bool feedback_gains = true;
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

  /// Throws std::invalid_argument naming the first field out of range (rate_hz in (0, 1000],
  /// iterations and threads >= 1, latency_ms >= 0 and finite, initial_gait not empty,
  /// gait_switch_lead_time >= 0 and finite).
  void validate() const;
};

/// Reads every MpcSettings field from the map @p node (keys = field names; dynamics "srbd" or
/// "full", latency_mode "fixed" or "measured"). Missing, unknown or malformed keys throw
/// ConfigError naming the file and the key.
MpcSettings loadMpcSettings(const ConfigNode& node);
/// loadMpcSettings(ConfigNode::loadFile(path)).
MpcSettings loadMpcSettings(const std::string& path);

}  // namespace legged_nmpc
