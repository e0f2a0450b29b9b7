// Compiled once in the core: GaitSchedule is not a template and is queried once per MPC update.
#include "legged_nmpc/ocp/gait/gait_schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace legged_nmpc {

GaitSchedule::GaitSchedule(GaitLibrary library, const std::string& initial_gait, double start_time,
                           double min_lead_time)
    : library_(std::move(library)), min_lead_time_(min_lead_time) {
  if (!std::isfinite(start_time)) {
    throw std::invalid_argument("GaitSchedule: start time is not finite");
  }
  if (!(std::isfinite(min_lead_time) && min_lead_time >= 0.0)) {
    throw std::invalid_argument("GaitSchedule: minimum lead time " +
                                std::to_string(min_lead_time) + " s must be finite and >= 0");
  }
  library_.at(initial_gait);  // throws for an unknown name
  segments_.push_back({start_time, library_.indexOf(initial_gait)});
}

double GaitSchedule::requestGait(const std::string& name, double t_request) {
  library_.at(name);  // throws for an unknown name, listing the known ones
  const int gait = library_.indexOf(name);
  if (!(t_request >= segments_.front().start - kTimeTolerance)) {
    throw std::invalid_argument("GaitSchedule::requestGait: request time " +
                                std::to_string(t_request) + " is before the start time " +
                                std::to_string(segments_.front().start));
  }
  const double t_earliest = t_request + min_lead_time_;
  while (segments_.size() > 1 && segments_.back().start > t_earliest + kTimeTolerance) {
    segments_.pop_back();
  }
  Segment& current = segments_.back();
  if (current.gait == gait) return current.start;
  const double period = library_.gaits()[current.gait].duration();
  const double cycles = std::ceil((t_earliest - current.start - kTimeTolerance) / period);
  const double switch_time = current.start + std::max(0.0, cycles) * period;
  if (switch_time <= current.start + kTimeTolerance) {
    current.gait = gait;  // the current segment begins at t_earliest: replace its gait
  } else {
    segments_.push_back({switch_time, gait});
  }
  return switch_time;
}

ContactFlags GaitSchedule::contactFlagsAt(double t) const {
  const int s = segmentAt(t);
  return s < 0 ? ContactFlags::stance() : flagsInSegment(s, t);
}

const Gait* GaitSchedule::gaitAt(double t) const {
  const int s = segmentAt(t);
  return s < 0 ? nullptr : &library_.gaits()[segments_[s].gait];
}

double GaitSchedule::gaitStartTime(double t) const {
  const int s = segmentAt(t);
  return segments_[s < 0 ? 0 : s].start;
}

void GaitSchedule::modeSchedule(double t0, double t1, ModeSchedule* out) const {
  if (!(t1 >= t0)) {
    throw std::invalid_argument("GaitSchedule::modeSchedule: t1 = " + std::to_string(t1) +
                                " is before t0 = " + std::to_string(t0));
  }
  out->reserve(64);
  double t_begin = t0;
  bool has_begin = false;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double start = phaseStart(leg, t0);
    if (start > -std::numeric_limits<double>::infinity()) {
      t_begin = std::min(t_begin, start);
      has_begin = true;
    }
  }
  double t = t0;
  if (has_begin) {
    out->reset(flagsLeftOf(t_begin));
    out->appendEvent(t_begin, contactFlagsAt(t_begin));
    t = t_begin;
  } else {
    out->reset(contactFlagsAt(t0));
  }
  // Legs in swing at t1 that have not landed yet (as a bit set: "in contact" = unfinished).
  const ContactFlags flags_t1 = contactFlagsAt(t1);
  ContactFlags unfinished_swings = ContactFlags::fly();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    unfinished_swings.setContact(leg, flags_t1.inSwing(leg));
  }
  const double t_limit = t1 + 2.0 * library_.maxDuration();
  for (;;) {
    ContactFlags mode;
    const double t_event = nextEvent(t, &mode);
    if (!(t_event < std::numeric_limits<double>::infinity())) break;
    if (t_event > t1 + kTimeTolerance) {
      if (unfinished_swings == ContactFlags::fly() || t_event > t_limit) break;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        if (mode.inContact(leg)) unfinished_swings.setContact(leg, false);
      }
    }
    out->appendEvent(t_event, mode);
    t = t_event;
  }
}

ModeSchedule GaitSchedule::modeSchedule(double t0, double t1) const {
  ModeSchedule out;
  modeSchedule(t0, t1, &out);
  return out;
}

// Last segment with start ≤ t (within tolerance), −1 before the schedule.
int GaitSchedule::segmentAt(double t) const {
  int s = static_cast<int>(segments_.size()) - 1;
  while (s >= 0 && segments_[s].start > t + kTimeTolerance) --s;
  return s;
}

// Flags of segment s's gait at t (right-continuous), t ≥ the segment start.
ContactFlags GaitSchedule::flagsInSegment(int s, double t) const {
  const Gait& gait = gaitOf(s);
  const double period = gait.duration();
  const double elapsed = t - segments_[s].start;
  const double cycle = std::max(0.0, std::floor((elapsed + kTimeTolerance) / period));
  const double phase = elapsed - cycle * period;
  return gait.modes()[gait.modeIndexAtPhase(phase + kTimeTolerance)];
}

// Flags of segment s's gait just before t (left limit), t > the segment start.
ContactFlags GaitSchedule::flagsLeftOfInSegment(int s, double t) const {
  const Gait& gait = gaitOf(s);
  const double period = gait.duration();
  const double elapsed = t - segments_[s].start;
  const double cycle = std::max(0.0, std::ceil((elapsed - kTimeTolerance) / period) - 1.0);
  const double phase = elapsed - cycle * period;  // in (0, period]
  int k = 0;
  while (k + 1 < gait.numModes() && gait.switching_times()[k + 1] < phase - kTimeTolerance) ++k;
  return gait.modes()[k];
}

// Flags just before t on the whole timeline.
ContactFlags GaitSchedule::flagsLeftOf(double t) const {
  int s = static_cast<int>(segments_.size()) - 1;
  while (s >= 0 && segments_[s].start >= t - kTimeTolerance) --s;
  return s < 0 ? ContactFlags::stance() : flagsLeftOfInSegment(s, t);
}

// The next gait event (mode boundary of the running gait or a segment start) strictly after
// t; its mode in *mode. The mode may equal the previous one (cycle boundary of "stance");
// ModeSchedule::appendEvent drops such non-switches. +∞ if there is none (standing before the
// start is handled by the first segment's start).
double GaitSchedule::nextEvent(double t, ContactFlags* mode) const {
  const int s = segmentAt(t);
  double best = std::numeric_limits<double>::infinity();
  if (s >= 0) {
    const Gait& gait = gaitOf(s);
    const double period = gait.duration();
    const double start = segments_[s].start;
    const double cycle = std::max(0.0, std::floor((t - start + kTimeTolerance) / period));
    const int n = gait.numModes();
    for (int c = 0; c < 2 && best == std::numeric_limits<double>::infinity(); ++c) {
      for (int k = 1; k <= n; ++k) {
        const double time = start + (cycle + c) * period + gait.switching_times()[k];
        if (time > t + kTimeTolerance) {
          best = time;
          *mode = gait.modes()[k % n];
          break;
        }
      }
    }
  }
  if (s + 1 < static_cast<int>(segments_.size())) {
    const double next_start = segments_[s + 1].start;
    if (next_start <= best + kTimeTolerance) {
      best = next_start;
      *mode = gaitOf(s + 1).modes()[0];
    }
  }
  return best;
}

// Latest time ≤ t at which foot `leg` switched between contact and swing; −∞ if it has been
// in contact since before the schedule began. Walks back at most about one cycle per segment
// in which the leg changes, and jumps over segments in which it does not.
double GaitSchedule::phaseStart(int leg, double t) const {
  const bool flag = contactFlagsAt(t).inContact(leg);
  int s = segmentAt(t);
  double t_hi = t;
  bool inclusive = true;  // an event exactly at t counts; at a segment start it does not
  while (s >= 0) {
    const Gait& gait = gaitOf(s);
    const double start = segments_[s].start;
    if (gait.legChanges(leg)) {
      const double period = gait.duration();
      const int n = gait.numModes();
      const double last_cycle =
          std::max(0.0, std::floor((t_hi - start + kTimeTolerance) / period));
      for (double cycle = last_cycle; cycle >= 0.0; cycle -= 1.0) {
        for (int k = n - 1; k >= 0; --k) {
          if (cycle == 0.0 && k == 0) break;  // the segment start: handled below
          const double time = start + cycle * period + gait.switching_times()[k];
          if (inclusive ? time > t_hi + kTimeTolerance : time >= t_hi - kTimeTolerance) continue;
          if (gait.modes()[(k + n - 1) % n].inContact(leg) != gait.modes()[k].inContact(leg)) {
            return time;
          }
        }
      }
    }
    const bool before = s == 0 ? true : flagsLeftOfInSegment(s - 1, start).inContact(leg);
    if (before != flag) return start;
    t_hi = start;
    inclusive = false;
    --s;
  }
  return -std::numeric_limits<double>::infinity();
}

}  // namespace legged_nmpc
