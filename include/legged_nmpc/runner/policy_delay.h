#pragma once
/// @file policy_delay.h
/// The latency model of the lockstep closed loop: a policy computed from the state at step k
/// reaches the controller at step k + d (d = the fixed latency, or the measured solve time, in
/// control steps). Until then the controller keeps the policy it had. A newer solve replaces a
/// pending one that has not been released yet (the controller only ever sees the newest).
///
/// Copies go into preallocated Policy storage (same horizon), so nothing allocates per step.

#include <cmath>

#include <utility>

#include "legged_nmpc/mpc/policy.h"

namespace legged_nmpc {

/// Holds the active and the pending policy (see the file comment).
class PolicyDelay {
 public:
  /// Storage for policies of @p horizon intervals.
  explicit PolicyDelay(int horizon) : active_(horizon), pending_(horizon) {}

  /// A policy solved at control step @p step that becomes usable @p delay_steps (≥ 0) later;
  /// with 0 it is active at once.
  void submit(const Policy& policy, long step, long delay_steps) {
    if (delay_steps <= 0) {
      active_ = policy;
      has_pending_ = false;
      return;
    }
    pending_ = policy;
    release_step_ = step + delay_steps;
    has_pending_ = true;
  }

  /// Activates the pending policy if its release step has come (call once per step, before
  /// submit() of the same step). Returns true if the active policy changed.
  bool advance(long step) {
    if (!has_pending_ || step < release_step_) return false;
    std::swap(active_, pending_);  // no copy of the N gains (24 x 24 each); pending_ is stale
    has_pending_ = false;
    return true;
  }

  /// The policy the controller uses now (invalid until the first release).
  const Policy& active() const { return active_; }
  /// True while a policy waits for its release.
  bool hasPending() const { return has_pending_; }
  /// Release step of the pending policy.
  long releaseStep() const { return release_step_; }

  /// Control steps of a latency of @p latency_s seconds at timestep @p dt (rounded to the
  /// nearest step; a measured solve time is rounded UP, since the result is not there before).
  static long steps(double latency_s, double dt, bool round_up = false) {
    const double x = latency_s / dt;
    return static_cast<long>(round_up ? std::ceil(x - 1e-9) : std::llround(x));
  }

 private:
  Policy active_;
  Policy pending_;
  long release_step_ = 0;
  bool has_pending_ = false;
};

}  // namespace legged_nmpc
