#pragma once
/// @file policy.h
/// What the MPC hands to the whole-body controller: the optimal trajectories of one solve, its
/// mode schedule and its feedback gains, evaluable at any time inside the window.
///
/// Node convention (docs/method_notes.md note 7): N intervals, nodes t_0 < … < t_N, states x_0..x_N, inputs
/// u_0..u_{N−1}. The OCP holds u constant over an interval (RK4 with a zero-order-hold input),
/// so the policy does too: for t in [t_k, t_{k+1})
///   x*(t) = linear interpolation of x_k, x_{k+1},   u*(t) = u_k,   K(t) = K_k,
///   contact flags = those of interval k,
/// and the feedback law is u(t) = u*(t) + K(t) (x_measured − x*(t)).
/// Outside [t_0, t_N] evaluate() clamps to the ends and reports it (the caller decides whether a
/// stale policy is acceptable; see WBC settings).

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {

/// Feedback gain ∂u/∂x (24×24).
using FeedbackGain = Eigen::Matrix<double, kInputDim, kStateDim>;

/// One evaluation of a Policy.
struct PolicySample {
  StateVector x = StateVector::Zero();  ///< planned state x*(t)
  InputVector u = InputVector::Zero();  ///< planned input u*(t)
  const FeedbackGain* K = nullptr;      ///< gain of the interval (points into the Policy)
  ContactFlags contacts;                ///< planned contact flags of the interval
  int interval = 0;                     ///< k with t in [t_k, t_{k+1})
  bool clamped = false;                 ///< t was outside [t_0, t_N]
};

/// The optimal trajectories of one MPC solve (preallocated for N intervals).
class Policy {
 public:
  Policy() = default;
  /// Allocates storage for @p horizon intervals.
  explicit Policy(int horizon) { resize(horizon); }

  /// Allocates storage for @p horizon intervals (not in the control loop).
  void resize(int horizon) {
    if (horizon < 1) throw std::invalid_argument("Policy horizon must be >= 1, got " +
                                                 std::to_string(horizon));
    times.assign(static_cast<std::size_t>(horizon) + 1, 0.0);
    states.assign(static_cast<std::size_t>(horizon) + 1, StateVector::Zero());
    inputs.assign(static_cast<std::size_t>(horizon), InputVector::Zero());
    gains.assign(static_cast<std::size_t>(horizon), FeedbackGain::Zero());
    contacts.assign(static_cast<std::size_t>(horizon), ContactFlags::stance());
    valid = false;
  }

  int horizon() const { return static_cast<int>(inputs.size()); }
  double startTime() const { return times.front(); }
  double endTime() const { return times.back(); }

  /// Interval k with t in [t_k, t_{k+1}) (clamped to 0..N−1). Binary search, no allocation.
  int intervalAt(double t) const {
    const auto it = std::upper_bound(times.begin(), times.end(), t);
    const int k = static_cast<int>(it - times.begin()) - 1;
    return std::clamp(k, 0, horizon() - 1);
  }

  /// Evaluates x*(t), u*(t), K(t) and the contact flags (see the file comment).
  void evaluate(double t, PolicySample* out) const {
    const int k = intervalAt(t);
    const double t0 = times[static_cast<std::size_t>(k)];
    const double t1 = times[static_cast<std::size_t>(k) + 1];
    out->clamped = t < times.front() || t > times.back();
    const double alpha = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
    out->x = (1.0 - alpha) * states[static_cast<std::size_t>(k)] +
             alpha * states[static_cast<std::size_t>(k) + 1];
    out->u = inputs[static_cast<std::size_t>(k)];
    out->K = &gains[static_cast<std::size_t>(k)];
    out->contacts = contacts[static_cast<std::size_t>(k)];
    out->interval = k;
  }

  std::vector<double> times;          ///< t_0..t_N (N+1), strictly increasing (s)
  std::vector<StateVector> states;    ///< x_0..x_N (N+1)
  std::vector<InputVector> inputs;    ///< u_0..u_{N−1} (N)
  std::vector<FeedbackGain> gains;    ///< K_0..K_{N−1} (N), original input space
  std::vector<ContactFlags> contacts; ///< contact flags of intervals 0..N−1 (N)
  bool valid = false;                 ///< false until an MPC solve filled it
};

}  // namespace legged_nmpc
