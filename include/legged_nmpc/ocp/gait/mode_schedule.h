#pragma once
/// @file mode_schedule.h
/// A mode schedule: the contact flags over a time window (paper §2.3: mode C_j lasts from t_j^0
/// to t_j^f).
///
/// Representation (as in the reference toolbox): n event times e_0 < … < e_{n-1} and n + 1
/// modes m_0 … m_n. Mode m_i is active on [e_{i-1}, e_i), with e_{-1} = −∞ and e_n = +∞, so
/// m_0 extends to the left of the first event and m_n to the right of the last one. The
/// schedule is right-continuous: AT an event time the new mode is active (a node placed at a
/// switch time belongs to the mode that starts there).
///
/// Every event is a real switch: consecutive modes always differ (appendEvent() merges a mode
/// equal to the last one). Queries allocate nothing.

#include <algorithm>
#include <limits>
#include <vector>

#include "legged_nmpc/ocp/gait/contact_flags.h"

namespace legged_nmpc {

/// The contact phase (stance or swing) of one leg around a time t.
struct LegPhase {
  bool in_contact = true;  ///< true: stance phase; false: swing phase
  /// Time at which this phase started (s); −∞ if it started before the schedule's first event.
  double start_time = -std::numeric_limits<double>::infinity();
  /// Time at which this phase ends (s); +∞ if it lasts beyond the schedule's last event.
  double end_time = std::numeric_limits<double>::infinity();

  /// True if the start time is known (finite).
  bool hasStart() const { return start_time > -std::numeric_limits<double>::infinity(); }
  /// True if the end time is known (finite).
  bool hasEnd() const { return end_time < std::numeric_limits<double>::infinity(); }
};

/// Contact flags over time: n event times, n + 1 modes (see the file comment).
class ModeSchedule {
 public:
  /// All four feet in contact at all times.
  ModeSchedule() : modes_{ContactFlags::stance()} {}
  /// @p mode at all times.
  explicit ModeSchedule(ContactFlags mode) : modes_{mode} {}
  /// From event times (n, strictly increasing, finite) and modes (n + 1). Equal consecutive
  /// modes are merged. Throws std::invalid_argument on a size mismatch or bad times.
  ModeSchedule(const std::vector<double>& event_times, const std::vector<ContactFlags>& modes);

  /// Makes the schedule "@p mode at all times", keeping the allocated capacity.
  void reset(ContactFlags mode);
  /// Reserves room for @p num_events events so that appendEvent() does not allocate.
  void reserve(int num_events);
  /// Switches to @p mode at @p time, which must be finite and later than the last event
  /// (std::invalid_argument otherwise). A mode equal to the current last mode is not a switch
  /// and is ignored. Does not allocate within the reserved capacity.
  void appendEvent(double time, ContactFlags mode);

  /// Event (switch) times, strictly increasing (n).
  const std::vector<double>& event_times() const { return event_times_; }
  /// Modes (n + 1); modes()[i] is active on [event_times()[i-1], event_times()[i]).
  const std::vector<ContactFlags>& modes() const { return modes_; }
  /// Number of events n.
  int numEvents() const { return static_cast<int>(event_times_.size()); }

  /// Index i of the mode active at @p t (right-continuous), 0..n.
  int modeIndexAt(double t) const {
    return static_cast<int>(std::upper_bound(event_times_.begin(), event_times_.end(), t) -
                            event_times_.begin());
  }
  /// Contact flags at @p t.
  ContactFlags contactFlagsAt(double t) const { return modes_[modeIndexAt(t)]; }
  /// True if foot @p leg (0..3) is in contact at @p t.
  bool inContact(int leg, double t) const { return contactFlagsAt(t).inContact(leg); }

  /// Switch times inside the closed interval [@p t0, @p t1], increasing, written into @p out
  /// (cleared first; no allocation within its capacity). The MPC time grid puts a node at each.
  void switchTimes(double t0, double t1, std::vector<double>* out) const;
  /// As above, returning a new vector.
  std::vector<double> switchTimes(double t0, double t1) const;

  /// The stance or swing phase of foot @p leg that is active at @p t: consecutive modes with the
  /// same flag for this leg form one phase. O(n), no allocation.
  LegPhase legPhaseAt(int leg, double t) const;

  /// First lift-off of foot @p leg at a time ≥ @p t (the start of its next swing phase, or @p t
  /// itself if a swing starts exactly there); +∞ if none is scheduled.
  double nextLiftoffTime(int leg, double t) const { return nextChangeTime(leg, t, false); }
  /// First touchdown of foot @p leg at a time ≥ @p t; +∞ if none is scheduled.
  double nextTouchdownTime(int leg, double t) const { return nextChangeTime(leg, t, true); }

 private:
  double nextChangeTime(int leg, double t, bool to_contact) const;

  std::vector<double> event_times_;
  std::vector<ContactFlags> modes_;
};

}  // namespace legged_nmpc
