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

#include <string>
#include <vector>

#include "legged_nmpc/ocp/gait/contact_flags.h"
#include "legged_nmpc/ocp/gait/gait.h"
#include "legged_nmpc/ocp/gait/mode_schedule.h"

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
               double min_lead_time = 0.0);

  /// Requests gait @p name at time @p t_request. With t_e = t_request + min_lead_time(): every
  /// switch scheduled at or after t_e is cancelled, and @p name starts at the first cycle
  /// boundary ≥ t_e of the gait that then runs at t_e. Returns the time from which @p name runs
  /// (if it is the gait running at t_e: the time it has been, or will be, running since; nothing
  /// else changes). Throws std::invalid_argument for an unknown gait or t_request before the
  /// start time.
  double requestGait(const std::string& name, double t_request);

  /// Contact flags at @p t (right-continuous).
  ContactFlags contactFlagsAt(double t) const;
  /// The gait running at @p t; nullptr before the start time (standing).
  const Gait* gaitAt(double t) const;
  /// Start time of the gait running at @p t (the schedule's start time before it).
  double gaitStartTime(double t) const;

  /// Writes into @p out the modes over [@p t0, @p t1] (the MPC horizon), extended so that the
  /// swing planner and the time grid know every phase they touch:
  ///  * to the left back to the start of the phase (stance or swing) of every leg at t0, so that
  ///    the lift-off time of a swing in progress at t0 is an event of @p out (a leg that has
  ///    stood since before the schedule began has no start: −∞);
  ///  * to the right beyond t1 until every foot in swing at t1 has touched down, looking at most
  ///    2 · (longest gait cycle) past t1 (a foot that never lands — pawup — keeps an open end).
  /// Allocation-free once @p out has the capacity (it reserves 64 events). Throws
  /// std::invalid_argument if t1 < t0.
  void modeSchedule(double t0, double t1, ModeSchedule* out) const;
  /// As above, returning a new schedule.
  ModeSchedule modeSchedule(double t0, double t1) const;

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

  // The implementation (src/ocp/gait_schedule.cpp) says what each of these computes.
  int segmentAt(double t) const;
  ContactFlags flagsInSegment(int s, double t) const;
  ContactFlags flagsLeftOfInSegment(int s, double t) const;
  ContactFlags flagsLeftOf(double t) const;
  double nextEvent(double t, ContactFlags* mode) const;
  double phaseStart(int leg, double t) const;

  GaitLibrary library_;
  double min_lead_time_;           // s, >= 0
  std::vector<Segment> segments_;  // sorted by start, at least one
};

}  // namespace legged_nmpc
