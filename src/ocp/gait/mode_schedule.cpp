// Compiled once in the core: building and scanning schedules is not on a per-element hot path;
// the O(log n) lookups (modeIndexAt, contactFlagsAt, inContact) stay inline in the header.
#include "legged_nmpc/ocp/gait/mode_schedule.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace legged_nmpc {

ModeSchedule::ModeSchedule(const std::vector<double>& event_times,
                           const std::vector<ContactFlags>& modes) {
  if (modes.size() != event_times.size() + 1) {
    throw std::invalid_argument("ModeSchedule: " + std::to_string(event_times.size()) +
                                " event times need " + std::to_string(event_times.size() + 1) +
                                " modes, got " + std::to_string(modes.size()));
  }
  reset(modes[0]);
  reserve(static_cast<int>(event_times.size()));
  for (std::size_t i = 0; i < event_times.size(); ++i) appendEvent(event_times[i], modes[i + 1]);
}

void ModeSchedule::reset(ContactFlags mode) {
  event_times_.clear();
  modes_.clear();
  modes_.push_back(mode);
}

void ModeSchedule::reserve(int num_events) {
  event_times_.reserve(num_events);
  modes_.reserve(num_events + 1);
}

void ModeSchedule::appendEvent(double time, ContactFlags mode) {
  if (!(time > -std::numeric_limits<double>::infinity() &&
        time < std::numeric_limits<double>::infinity())) {
    throw std::invalid_argument("ModeSchedule::appendEvent: event time is not finite");
  }
  if (!event_times_.empty() && !(time > event_times_.back())) {
    throw std::invalid_argument("ModeSchedule::appendEvent: event time " +
                                std::to_string(time) + " does not exceed the last one (" +
                                std::to_string(event_times_.back()) + ")");
  }
  if (mode == modes_.back()) return;
  event_times_.push_back(time);
  modes_.push_back(mode);
}

void ModeSchedule::switchTimes(double t0, double t1, std::vector<double>* out) const {
  out->clear();
  auto it = std::lower_bound(event_times_.begin(), event_times_.end(), t0);
  for (; it != event_times_.end() && *it <= t1; ++it) out->push_back(*it);
}

std::vector<double> ModeSchedule::switchTimes(double t0, double t1) const {
  std::vector<double> out;
  switchTimes(t0, t1, &out);
  return out;
}

LegPhase ModeSchedule::legPhaseAt(int leg, double t) const {
  const int i = modeIndexAt(t);
  const bool flag = modes_[i].inContact(leg);
  int first = i;
  while (first > 0 && modes_[first - 1].inContact(leg) == flag) --first;
  int last = i;
  const int last_mode = static_cast<int>(modes_.size()) - 1;
  while (last < last_mode && modes_[last + 1].inContact(leg) == flag) ++last;
  LegPhase phase;
  phase.in_contact = flag;
  if (first > 0) phase.start_time = event_times_[first - 1];
  if (last < last_mode) phase.end_time = event_times_[last];
  return phase;
}

// First event ≥ t after which foot `leg` has contact flag `to_contact` while it did not have
// it before.
double ModeSchedule::nextChangeTime(int leg, double t, bool to_contact) const {
  auto it = std::lower_bound(event_times_.begin(), event_times_.end(), t);
  for (; it != event_times_.end(); ++it) {
    const std::size_t i = static_cast<std::size_t>(it - event_times_.begin());
    if (modes_[i + 1].inContact(leg) == to_contact && modes_[i].inContact(leg) != to_contact) {
      return *it;
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace legged_nmpc
