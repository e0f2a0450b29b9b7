#pragma once
/// @file gait_schedule.h
/// The gait clock: repeats a gait from a start time and switches gaits on request; cuts mode
/// schedules for the MPC horizon out of it.
///
/// Timeline. The schedule is a sequence of segments (start time, gait); segment k repeats its
/// gait's cycle from its start until the next segment starts. Before the first segment (the
/// start time given to the constructor) the robot stands: all feet in contact. Everything is a
/// pure function of the requests and the query times: no wall clock, no hidden state.
///
/// Gait switches happen at the first CYCLE BOUNDARY of the running gait at or after the request
/// time plus the minimum lead time L (a constructor argument, 0 by default): trot from 0 s,
/// L = 0, request at 0.5 s → the new gait starts at 0.7 s; with L = 0.3 s it starts at 1.4 s.
/// Why the lead: a receding-horizon planner that is told of a switch only at the switch has no
/// time to prepare for it (shift the centre of mass over the new support, converge its
/// real-time iterations on the new mode sequence); with L > 0 every switch is known at least L
/// in advance (mpc_settings.h, gait_switch_lead_time, says how much the MPC needs). Why the
/// cycle boundary and not the next touchdown: every gait template starts its cycle with a full
/// set of touchdowns of the feet that were swinging in its last mode (trot: LF and RH land at
/// 0.7 s), so at a boundary no swing is cut short; a switch at an arbitrary touchdown could
/// start the new gait in the middle of a swing of another leg and produce swings of a few
/// milliseconds. The new gait then starts at the beginning of its own cycle and repeats from
/// there. Switching from or to "stance" is therefore clean: stance → trot at a 0.5 s boundary of
/// stance lifts off the first trot pair there; trot → stance at a 0.7 s boundary lands the pair
/// in swing. One limit of the rule: the templates that end in a flight phase (flying_trot, pace,
/// skipping) lift a pair off at the start of that flight (20–30 ms before the boundary) to land
/// it in the next cycle; a switch to a gait that has this pair in contact at its start (stance,
/// for example) lands it at the boundary after that short swing, which the swing planner scales
/// down (swing_time_scale). Any switch instant of these gaits cuts some swing; the boundary cuts
/// the least for all other templates.
///
/// The schedule before t_request + L is frozen, so that no plan ever sees its near future
/// change: a request cancels every switch scheduled at or after t_request + L (the latest
/// request wins) and keeps the ones before, and "the running gait" is the one that runs at
/// t_request + L. Requesting that gait again cancels the later switches and changes nothing
/// else (in particular a repeated request does not postpone its own pending switch).
/// Requests are meant to be made with non-decreasing request times, as the MPC does.
///
/// Floating point: event times are computed as start + c·T + τ_k; times within kTimeTolerance
/// of an event count as at the event (right-continuous, like ModeSchedule).

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "legged_nmpc/ocp/contact_flags.h"
#include "legged_nmpc/ocp/gait.h"
#include "legged_nmpc/ocp/mode_schedule.h"

namespace legged_nmpc {

/// A gait clock over a GaitLibrary (see the file comment for the switching rule).
class GaitSchedule {
 public:
  /// Times closer than this to an event are treated as at the event (s).
  static constexpr double kTimeTolerance = 1e-9;

  /// Runs @p initial_gait from @p start_time (standing before); later switches take effect no
  /// sooner than @p min_lead_time (s) after their request (see the file comment). Throws
  /// std::invalid_argument for an unknown gait (the message lists the known ones), a non-finite
  /// start time or a lead time that is negative or not finite.
  GaitSchedule(GaitLibrary library, const std::string& initial_gait, double start_time,
               double min_lead_time = 0.0)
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

  /// Requests gait @p name at time @p t_request. With t_e = t_request + min_lead_time(): every
  /// switch scheduled at or after t_e is cancelled, and @p name starts at the first cycle
  /// boundary ≥ t_e of the gait that then runs at t_e. Returns the time from which @p name runs
  /// (if it is the gait running at t_e: the time it has been, or will be, running since; nothing
  /// else changes). Throws std::invalid_argument for an unknown gait or t_request before the
  /// start time.
  double requestGait(const std::string& name, double t_request) {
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

  /// Contact flags at @p t (right-continuous).
  ContactFlags contactFlagsAt(double t) const {
    const int s = segmentAt(t);
    return s < 0 ? ContactFlags::stance() : flagsInSegment(s, t);
  }
  /// The gait running at @p t; nullptr before the start time (standing).
  const Gait* gaitAt(double t) const {
    const int s = segmentAt(t);
    return s < 0 ? nullptr : &library_.gaits()[segments_[s].gait];
  }
  /// Start time of the gait running at @p t (the schedule's start time before it).
  double gaitStartTime(double t) const {
    const int s = segmentAt(t);
    return segments_[s < 0 ? 0 : s].start;
  }

  /// Writes into @p out the modes over [@p t0, @p t1] (the MPC horizon), extended so that the
  /// swing planner and the time grid know every phase they touch:
  ///  * to the left back to the start of the phase (stance or swing) of every leg at t0, so that
  ///    the lift-off time of a swing in progress at t0 is an event of @p out (a leg that has
  ///    stood since before the schedule began has no start: −∞);
  ///  * to the right beyond t1 until every foot in swing at t1 has touched down, looking at most
  ///    2 · (longest gait cycle) past t1 (a foot that never lands — pawup — keeps an open end).
  /// Allocation-free once @p out has the capacity (it reserves 64 events). Throws
  /// std::invalid_argument if t1 < t0.
  void modeSchedule(double t0, double t1, ModeSchedule* out) const {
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
  /// As above, returning a new schedule.
  ModeSchedule modeSchedule(double t0, double t1) const {
    ModeSchedule out;
    modeSchedule(t0, t1, &out);
    return out;
  }

  /// The gait library the schedule draws from.
  const GaitLibrary& library() const { return library_; }
  /// The schedule's start time (s).
  double start_time() const { return segments_.front().start; }
  /// Minimum time between a request and the switch it causes (s; see the file comment).
  double min_lead_time() const { return min_lead_time_; }

 private:
  struct Segment {
    double start;  // s
    int gait;      // index into library_.gaits()
  };

  const Gait& gaitOf(int s) const { return library_.gaits()[segments_[s].gait]; }

  // Last segment with start ≤ t (within tolerance), −1 before the schedule.
  int segmentAt(double t) const {
    int s = static_cast<int>(segments_.size()) - 1;
    while (s >= 0 && segments_[s].start > t + kTimeTolerance) --s;
    return s;
  }

  // Flags of segment s's gait at t (right-continuous), t ≥ the segment start.
  ContactFlags flagsInSegment(int s, double t) const {
    const Gait& gait = gaitOf(s);
    const double period = gait.duration();
    const double elapsed = t - segments_[s].start;
    const double cycle = std::max(0.0, std::floor((elapsed + kTimeTolerance) / period));
    const double phase = elapsed - cycle * period;
    return gait.modes()[gait.modeIndexAtPhase(phase + kTimeTolerance)];
  }

  // Flags of segment s's gait just before t (left limit), t > the segment start.
  ContactFlags flagsLeftOfInSegment(int s, double t) const {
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
  ContactFlags flagsLeftOf(double t) const {
    int s = static_cast<int>(segments_.size()) - 1;
    while (s >= 0 && segments_[s].start >= t - kTimeTolerance) --s;
    return s < 0 ? ContactFlags::stance() : flagsLeftOfInSegment(s, t);
  }

  // The next gait event (mode boundary of the running gait or a segment start) strictly after
  // t; its mode in *mode. The mode may equal the previous one (cycle boundary of "stance");
  // ModeSchedule::appendEvent drops such non-switches. +∞ if there is none (standing before the
  // start is handled by the first segment's start).
  double nextEvent(double t, ContactFlags* mode) const {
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
  double phaseStart(int leg, double t) const {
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

  GaitLibrary library_;
  double min_lead_time_;           // s, >= 0
  std::vector<Segment> segments_;  // sorted by start, at least one
};

}  // namespace legged_nmpc
