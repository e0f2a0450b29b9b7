#pragma once
/// @file policy_delay.h
/// The latency model of the lockstep closed loop: a policy computed from the state at step k
/// reaches the controller at step k + d (d = the fixed latency, or the measured solve time, in
/// control steps). Until then the controller keeps the policy it had.
///
/// Policies in flight form a FIFO: with a latency longer than the MPC period, several solves
/// are on their way at once (as with a pipelined MPC), and each is released at its own step, in
/// the order they were solved; releases never overtake each other (a release step is at least
/// the previous one). If more than max_pending are in flight, the newest pending one is replaced
/// by the newer solve (it would have been superseded by it right after its release anyway).
///
/// Copies go into preallocated Policy storage (same horizon), so nothing allocates per step.

#include <algorithm>
#include <cmath>
#include <vector>

#include "legged_nmpc/mpc/policy.h"

namespace legged_nmpc {

/// Holds the active policy and the ones in flight (see the file comment).
class PolicyDelay {
 public:
  /// Storage for policies of @p horizon intervals and up to @p max_pending (≥ 1) in flight.
  explicit PolicyDelay(int horizon, int max_pending = 1);

  /// Slots a loop needs so that no solve is dropped: one per MPC period that fits into the
  /// latency, plus one.
  static int slotsFor(long delay_steps, long period_steps) {
    const long period = std::max<long>(1, period_steps);
    return static_cast<int>(std::max<long>(0, delay_steps) / period + 1);
  }

  /// A policy solved at control step @p step that becomes usable @p delay_steps (≥ 0) later;
  /// with 0 it is active at once (and everything still in flight is dropped: it is older).
  void submit(const Policy& policy, long step, long delay_steps);

  /// Activates the newest pending policy whose release step has come and drops the older ones
  /// (call once per step, before submit() of the same step). Returns true if the active policy
  /// changed.
  bool advance(long step);

  /// The policy the controller uses now (invalid until the first release).
  const Policy& active() const { return active_; }
  /// True while a policy is in flight.
  bool hasPending() const { return count_ > 0; }
  /// Policies in flight.
  int numPending() const { return count_; }
  /// Release step of the next policy to be released (meaningful if hasPending()).
  long releaseStep() const { return release_[head_]; }

  /// Control steps of a latency of @p latency_s seconds at timestep @p dt (rounded to the
  /// nearest step; a measured solve time is rounded UP, since the result is not there before).
  static long steps(double latency_s, double dt, bool round_up = false) {
    const double x = latency_s / dt;
    return static_cast<long>(round_up ? std::ceil(x - 1e-9) : std::llround(x));
  }

 private:
  int capacity() const { return static_cast<int>(slots_.size()); }
  std::size_t slot(int i) const { return (head_ + static_cast<std::size_t>(i)) % slots_.size(); }

  Policy active_;
  std::vector<Policy> slots_;  // ring buffer: count_ policies from head_
  std::vector<long> release_;  // release step per slot
  std::size_t head_ = 0;
  int count_ = 0;
};

}  // namespace legged_nmpc
