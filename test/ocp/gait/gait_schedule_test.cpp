#include "legged_nmpc/ocp/gait/gait_schedule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "allocation_counter.h"

namespace legged_nmpc {
namespace {

using testing::AllocationCounter;
constexpr int kLF = 0, kRF = 1, kLH = 2, kRH = 3;
const ContactFlags kLfRh = ContactFlags::parse("LF_RH");
const ContactFlags kRfLh = ContactFlags::parse("RF_LH");
const ContactFlags kLfLh = ContactFlags::parse("LF_LH");
const ContactFlags kRfRh = ContactFlags::parse("RF_RH");

const GaitLibrary& library() {
  static const GaitLibrary lib =
      loadGaitLibrary(std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/gaits.yaml");
  return lib;
}

// The mode of @p gait at absolute time @p t when it runs from @p start (independent oracle:
// plain modulo arithmetic on the template, away from switching times).
ContactFlags oracle(const Gait& gait, double start, double t) {
  const double phase = std::fmod(t - start, gait.duration());
  return gait.modes()[gait.modeIndexAtPhase(phase)];
}

// True if @p t is within 1e-8 s of an event of @p modes.
bool nearEvent(const ModeSchedule& modes, double t) {
  for (const double e : modes.event_times()) {
    if (std::abs(t - e) < 1e-8) return true;
  }
  return false;
}

TEST(GaitSchedule, TrotFromZero) {
  const GaitSchedule schedule(library(), "trot", 0.0);
  EXPECT_EQ(schedule.contactFlagsAt(-0.1), ContactFlags::stance());  // standing before start
  EXPECT_EQ(schedule.contactFlagsAt(0.1), kLfRh);
  EXPECT_EQ(schedule.contactFlagsAt(0.4), kRfLh);
  EXPECT_EQ(schedule.gaitAt(0.4)->name(), "trot");
  EXPECT_EQ(schedule.gaitAt(-0.1), nullptr);
}

TEST(GaitSchedule, RepeatsOverManyCycles) {
  const GaitSchedule schedule(library(), "trot", 0.0);
  const Gait& trot = library().at("trot");
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> time(0.0, 50.0);
  for (int i = 0; i < 1000; ++i) {
    const double t = time(rng);
    const double phase = std::fmod(t, 0.35);
    if (phase < 1e-6 || phase > 0.35 - 1e-6) continue;  // too close to a switch for the oracle
    ASSERT_EQ(schedule.contactFlagsAt(t), oracle(trot, 0.0, t)) << "t = " << t;
  }
  // Several cycles: the mode sequence alternates exactly at k · 0.35 s.
  // (Point queries of GaitSchedule count times within kTimeTolerance of a switch as at the
  // switch; ModeSchedule compares exactly. Sample between switches.)
  const ModeSchedule modes = schedule.modeSchedule(2.0, 3.0);
  for (int i = 0; i < 100; ++i) {
    const double t = 2.0 + 0.01 * i + 0.005;
    ASSERT_EQ(modes.contactFlagsAt(t), schedule.contactFlagsAt(t)) << t;
  }
  for (const double e : modes.switchTimes(2.0, 3.0)) {
    EXPECT_NEAR(std::fmod(e + 1e-9, 0.35), 0.0, 1e-8) << e;
  }
}

TEST(GaitSchedule, EveryGaitRepeatsItsTemplate) {
  std::mt19937 rng(7);
  for (const Gait& gait : library().gaits()) {
    const double start = 0.3;
    const GaitSchedule schedule(library(), gait.name(), start);
    std::uniform_real_distribution<double> time(start, start + 5.0 * gait.duration());
    for (int i = 0; i < 300; ++i) {
      const double t = time(rng);
      const double phase = std::fmod(t - start, gait.duration());
      bool near_switch = false;
      for (const double tau : gait.switching_times()) near_switch |= std::abs(phase - tau) < 1e-6;
      if (near_switch) continue;
      ASSERT_EQ(schedule.contactFlagsAt(t), oracle(gait, start, t)) << gait.name() << " t=" << t;
    }
  }
}

TEST(GaitSchedule, SwitchTakesEffectAtTheNextCycleBoundary) {
  GaitSchedule schedule(library(), "trot", 0.0);
  EXPECT_DOUBLE_EQ(schedule.requestGait("pace", 0.5), 0.7);
  EXPECT_EQ(schedule.contactFlagsAt(0.6), kRfLh);  // still trot
  EXPECT_EQ(schedule.gaitAt(0.69)->name(), "trot");
  EXPECT_EQ(schedule.gaitAt(0.7)->name(), "pace");
  EXPECT_DOUBLE_EQ(schedule.gaitStartTime(0.9), 0.7);
  const Gait& pace = library().at("pace");
  // pace from 0.7: LF_LH [0.7, 0.98), FLY [0.98, 1.0), RF_RH [1.0, 1.28), FLY, LF_LH at 1.3 ...
  EXPECT_EQ(schedule.contactFlagsAt(0.8), kLfLh);
  EXPECT_EQ(schedule.contactFlagsAt(0.99), ContactFlags::fly());
  EXPECT_EQ(schedule.contactFlagsAt(1.1), kRfRh);
  for (double t = 0.71; t < 10.0; t += 0.0137) {
    const double phase = std::fmod(t - 0.7, 0.6);
    bool near_switch = false;
    for (const double tau : pace.switching_times()) near_switch |= std::abs(phase - tau) < 1e-6;
    if (!near_switch) {
      ASSERT_EQ(schedule.contactFlagsAt(t), oracle(pace, 0.7, t)) << t;
    }
  }
  // The horizon across the switch: trot events, then pace events.
  const ModeSchedule modes = schedule.modeSchedule(0.5, 1.5);
  const std::vector<double> switches = modes.switchTimes(0.5, 1.5);
  const std::vector<double> expected = {0.7, 0.98, 1.0, 1.28, 1.3};
  ASSERT_EQ(switches.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(switches[i], expected[i], 1e-12);
  EXPECT_EQ(modes.contactFlagsAt(0.7), kLfLh);
}

TEST(GaitSchedule, RequestAtABoundarySwitchesThere) {
  GaitSchedule schedule(library(), "trot", 0.0);
  EXPECT_DOUBLE_EQ(schedule.requestGait("pace", 1.4), 1.4);
  EXPECT_EQ(schedule.gaitAt(1.4)->name(), "pace");
}

TEST(GaitSchedule, LaterRequestCancelsAPendingSwitch) {
  GaitSchedule schedule(library(), "trot", 0.0);
  schedule.requestGait("pace", 0.5);                         // at 0.7
  EXPECT_DOUBLE_EQ(schedule.requestGait("stance", 0.6), 0.7);  // replaces pace at 0.7
  EXPECT_EQ(schedule.gaitAt(0.8)->name(), "stance");
  schedule.requestGait("pace", 0.8);                          // at 1.0
  EXPECT_DOUBLE_EQ(schedule.requestGait("stance", 0.9), 0.7);  // cancels pace: stance continues
  EXPECT_EQ(schedule.gaitAt(1.2)->name(), "stance");
}

// With a lead L the switch comes at the first cycle boundary at or after t_request + L.
TEST(GaitSchedule, SwitchWithALeadTakesEffectAtTheFirstBoundaryAfterTheLead) {
  GaitSchedule schedule(library(), "trot", 0.0, 0.3);
  EXPECT_DOUBLE_EQ(schedule.min_lead_time(), 0.3);
  EXPECT_DOUBLE_EQ(schedule.requestGait("pace", 0.5), 1.4);  // 0.8 → trot boundary 1.4
  EXPECT_EQ(schedule.gaitAt(0.8)->name(), "trot");
  EXPECT_EQ(schedule.gaitAt(1.39)->name(), "trot");
  EXPECT_EQ(schedule.gaitAt(1.4)->name(), "pace");
  EXPECT_EQ(schedule.contactFlagsAt(1.5), kLfLh);

  GaitSchedule exact(library(), "trot", 0.0, 0.3);
  EXPECT_DOUBLE_EQ(exact.requestGait("pace", 0.4), 0.7);  // t_request + L is a boundary
  GaitSchedule just_after(library(), "trot", 0.0, 0.3);
  EXPECT_DOUBLE_EQ(just_after.requestGait("pace", 0.41), 1.4);

  // gait_tour's pace request: at a dynamic_walk boundary (cycle 1.0 s), so without a lead the
  // switch came at the request and the plan had no notice; with 0.3 s it gets one full cycle.
  GaitSchedule tour(library(), "dynamic_walk", 13.0, 0.3);
  EXPECT_DOUBLE_EQ(tour.requestGait("pace", 17.0), 18.0);
  GaitSchedule no_lead(library(), "dynamic_walk", 13.0);
  EXPECT_DOUBLE_EQ(no_lead.requestGait("pace", 17.0), 17.0);

  // From stance (cycle 0.5 s): a request at 0 starts the gait at 0.5, not at once.
  GaitSchedule standing(library(), "stance", 0.0, 0.3);
  EXPECT_DOUBLE_EQ(standing.requestGait("trot", 0.0), 0.5);
  EXPECT_EQ(standing.contactFlagsAt(0.49), ContactFlags::stance());
  EXPECT_EQ(standing.contactFlagsAt(0.5), kLfRh);
}

// The schedule before t_request + L is frozen: a pending switch inside the lead window stays,
// and the new gait starts at a boundary of the gait that runs at t_request + L.
TEST(GaitSchedule, ALeadFreezesTheSwitchesInsideItsWindow) {
  GaitSchedule schedule(library(), "trot", 0.0, 0.3);
  EXPECT_DOUBLE_EQ(schedule.requestGait("pace", 0.2), 0.7);
  EXPECT_DOUBLE_EQ(schedule.requestGait("stance", 0.5), 1.3);  // pace at 0.7 kept; 0.7 + 0.6
  EXPECT_EQ(schedule.gaitAt(0.69)->name(), "trot");
  EXPECT_EQ(schedule.gaitAt(0.7)->name(), "pace");
  EXPECT_EQ(schedule.gaitAt(1.29)->name(), "pace");
  EXPECT_EQ(schedule.gaitAt(1.3)->name(), "stance");
  // Requesting trot at 0.5: trot is the gait at 0.5 but pace runs at 0.8, so trot comes back
  // at a pace boundary (and the stance switch at 1.3 is cancelled).
  EXPECT_DOUBLE_EQ(schedule.requestGait("trot", 0.5), 1.3);
  EXPECT_EQ(schedule.gaitAt(0.9)->name(), "pace");
  EXPECT_EQ(schedule.gaitAt(1.3)->name(), "trot");
}

// Latest request wins for every switch at or after t_request + L, including one exactly there.
TEST(GaitSchedule, ALaterRequestCancelsTheSwitchesAfterItsLead) {
  GaitSchedule schedule(library(), "trot", 0.0, 0.3);
  EXPECT_DOUBLE_EQ(schedule.requestGait("pace", 0.5), 1.4);
  EXPECT_DOUBLE_EQ(schedule.requestGait("stance", 0.6), 1.4);  // replaces pace at 1.4
  EXPECT_EQ(schedule.gaitAt(1.5)->name(), "stance");
  EXPECT_DOUBLE_EQ(schedule.requestGait("trot", 0.7), 0.0);  // cancels stance: trot continues
  EXPECT_EQ(schedule.gaitAt(1.5)->name(), "trot");
  EXPECT_EQ(schedule.contactFlagsAt(1.5), kLfRh);

  GaitSchedule exact(library(), "trot", 0.0, 0.3);
  EXPECT_DOUBLE_EQ(exact.requestGait("pace", 0.4), 0.7);
  EXPECT_DOUBLE_EQ(exact.requestGait("stance", 0.4), 0.7);  // the switch at t + L is replaced
  EXPECT_EQ(exact.gaitAt(0.8)->name(), "stance");
}

// Repeating the request of a pending gait keeps its switch time: the request that scheduled
// it came earlier, so its switch is the earlier one (it is not pushed back by the lead).
TEST(GaitSchedule, ARepeatedRequestDoesNotPostponeItsSwitch) {
  GaitSchedule schedule(library(), "stance", 0.0, 0.3);
  EXPECT_DOUBLE_EQ(schedule.requestGait("trot", 1.0), 1.5);
  EXPECT_DOUBLE_EQ(schedule.requestGait("trot", 1.3), 1.5);  // not 2.0 (stance boundary ≥ 1.6)
  EXPECT_DOUBLE_EQ(schedule.requestGait("trot", 2.0), 1.5);  // running: its start time
  EXPECT_EQ(schedule.contactFlagsAt(1.49), ContactFlags::stance());
  EXPECT_EQ(schedule.contactFlagsAt(1.5), kLfRh);
}

// For every pair of gaits and random requests: no request changes the schedule before
// t_request + L, and every switch it causes is at a boundary at least L after it.
TEST(GaitSchedule, NoRequestChangesTheScheduleInsideItsLead) {
  constexpr double kLead = 0.3;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> step(0.0, 0.8);
  std::uniform_int_distribution<int> pick(0, library().size() - 1);
  for (int trial = 0; trial < 200; ++trial) {
    GaitSchedule schedule(library(), library().gaits()[pick(rng)].name(), 0.0, kLead);
    double t_request = 0.0;
    for (int r = 0; r < 6; ++r) {
      t_request += step(rng);
      const std::string& name = library().gaits()[pick(rng)].name();
      const GaitSchedule before = schedule;
      const double t_switch = schedule.requestGait(name, t_request);
      for (double t = 0.0; t < t_request + kLead - 1e-6; t += 0.0037) {
        ASSERT_EQ(schedule.contactFlagsAt(t), before.contactFlagsAt(t))
            << "trial " << trial << " request " << name << " at " << t_request << " t = " << t;
        ASSERT_EQ(schedule.gaitAt(t)->name(), before.gaitAt(t)->name()) << t;
      }
      ASSERT_EQ(schedule.gaitAt(t_switch)->name(), name);
      const double t_earliest = t_request + kLead;
      if (before.gaitAt(t_earliest)->name() == name) {  // already running then: no new switch
        EXPECT_EQ(t_switch, before.gaitStartTime(t_earliest));
      } else {
        EXPECT_GE(t_switch, t_request + kLead - 1e-9) << name << " at " << t_request;
        // At a cycle boundary of the gait before it.
        const double start = schedule.gaitStartTime(t_switch - 1e-6);
        const double period = schedule.gaitAt(t_switch - 1e-6)->duration();
        const double cycles = (t_switch - start) / period;
        EXPECT_NEAR(cycles, std::round(cycles), 1e-9) << name << " at " << t_request;
      }
    }
  }
}

TEST(GaitSchedule, StanceTrotStanceIsClean) {
  GaitSchedule schedule(library(), "stance", 0.0);
  EXPECT_DOUBLE_EQ(schedule.requestGait("trot", 0.2), 0.5);  // next stance boundary
  EXPECT_DOUBLE_EQ(schedule.requestGait("stance", 1.0), 1.2);  // next trot boundary (0.5 + 0.7)
  EXPECT_EQ(schedule.contactFlagsAt(0.49), ContactFlags::stance());
  EXPECT_EQ(schedule.contactFlagsAt(0.5), kLfRh);
  EXPECT_EQ(schedule.contactFlagsAt(0.9), kRfLh);
  EXPECT_EQ(schedule.contactFlagsAt(1.2), ContactFlags::stance());
  EXPECT_EQ(schedule.contactFlagsAt(5.0), ContactFlags::stance());

  const ModeSchedule modes = schedule.modeSchedule(0.0, 2.0);
  // Exactly three switches: lift-off of RF+LH at 0.5, swap at 0.85, touchdown of all at 1.2.
  const std::vector<double> switches = modes.switchTimes(-10.0, 10.0);
  ASSERT_EQ(switches.size(), 3u);
  EXPECT_NEAR(switches[0], 0.5, 1e-12);
  EXPECT_NEAR(switches[1], 0.85, 1e-12);
  EXPECT_NEAR(switches[2], 1.2, 1e-12);
  // Every swing is a full trot swing (0.35 s): nothing is cut short at either switch.
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double t_swing = leg == kLF || leg == kRH ? 1.0 : 0.6;
    const LegPhase phase = modes.legPhaseAt(leg, t_swing);
    EXPECT_FALSE(phase.in_contact) << leg;
    EXPECT_NEAR(phase.end_time - phase.start_time, 0.35, 1e-12) << leg;
  }
}

// Stance → gait → stance for the walking and trotting templates: every swing in the schedule is
// a complete swing of the template (none is cut at either switch) and the robot stands after.
TEST(GaitSchedule, StanceSwitchesCutNoSwingOfTheWalkingTemplates) {
  for (const std::string name : {"trot", "standing_trot", "standing_pace", "static_walk",
                                 "dynamic_walk", "lindyhop"}) {
    const Gait& gait = library().at(name);
    // Swing durations of the periodic gait, from a window far from its start.
    const GaitSchedule periodic(library(), name, 0.0);
    const double T = gait.duration();
    const ModeSchedule reference = periodic.modeSchedule(10 * T, 12 * T);
    std::vector<double> template_swings;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      for (double t = 10 * T; t < 12 * T; t += 0.005) {
        const LegPhase phase = reference.legPhaseAt(leg, t);
        if (!phase.in_contact) template_swings.push_back(phase.end_time - phase.start_time);
      }
    }
    GaitSchedule schedule(library(), "stance", 0.0);
    const double t_on = schedule.requestGait(name, 0.3);
    const double t_off = schedule.requestGait("stance", t_on + 2.0 * T + 0.1);
    const ModeSchedule modes = schedule.modeSchedule(0.0, t_off + 1.0);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      for (double t = 0.0; t < t_off + 1.0; t += 0.005) {
        const LegPhase phase = modes.legPhaseAt(leg, t);
        if (phase.in_contact) continue;
        const double duration = phase.end_time - phase.start_time;
        bool found = false;
        for (const double d : template_swings) found |= std::abs(d - duration) < 1e-9;
        EXPECT_TRUE(found) << name << " leg " << leg << ": swing of " << duration << " s at "
                           << phase.start_time;
      }
      EXPECT_TRUE(modes.legPhaseAt(leg, t_off).in_contact) << name;
      EXPECT_FALSE(modes.legPhaseAt(leg, t_off + 1.0).hasEnd()) << name;
    }
  }
}

// The documented limit: flying_trot → stance lands the pair that lifted off at the start of the
// final flight phase after 30 ms.
TEST(GaitSchedule, FlightTemplatesLandTheLastPairAtTheSwitch) {
  GaitSchedule schedule(library(), "flying_trot", 0.0);
  EXPECT_DOUBLE_EQ(schedule.requestGait("stance", 0.5), 0.6);
  const ModeSchedule modes = schedule.modeSchedule(0.5, 1.5);
  const LegPhase rf = modes.legPhaseAt(kRF, 0.58);
  EXPECT_FALSE(rf.in_contact);
  EXPECT_NEAR(rf.start_time, 0.57, 1e-12);
  EXPECT_NEAR(rf.end_time, 0.6, 1e-12);
}

TEST(GaitSchedule, HorizonIncludesLiftoffOfSwingsInProgressAtT0) {
  const GaitSchedule schedule(library(), "trot", 0.0);
  // At t0 = 0.5 RF_LH is in contact, LF and RH swing since 0.35.
  const ModeSchedule modes = schedule.modeSchedule(0.5, 1.5);
  const LegPhase lf = modes.legPhaseAt(kLF, 0.5);
  EXPECT_FALSE(lf.in_contact);
  EXPECT_NEAR(lf.start_time, 0.35, 1e-12);
  EXPECT_NEAR(lf.end_time, 0.7, 1e-12);
  const LegPhase rf = modes.legPhaseAt(kRF, 0.5);
  EXPECT_TRUE(rf.in_contact);
  EXPECT_NEAR(rf.start_time, 0.35, 1e-12);
  EXPECT_NEAR(rf.end_time, 0.7, 1e-12);
}

TEST(GaitSchedule, HorizonExtendsToTheTouchdownOfSwingsInProgressAtT1) {
  const GaitSchedule schedule(library(), "trot", 0.0);
  // t1 = 1.5: RF and LH swing on [1.4, 1.75); the touchdown at 1.75 must be in the schedule.
  const ModeSchedule modes = schedule.modeSchedule(0.5, 1.5);
  for (const int leg : {kRF, kLH}) {
    const LegPhase phase = modes.legPhaseAt(leg, 1.5);
    EXPECT_FALSE(phase.in_contact);
    EXPECT_NEAR(phase.start_time, 1.4, 1e-12);
    ASSERT_TRUE(phase.hasEnd());
    EXPECT_NEAR(phase.end_time, 1.75, 1e-12);
  }
  EXPECT_LT(modes.event_times().back(), 1.75 + 1e-9);  // and not further than needed

  // Static walk (one leg at a time, 0.3 s swings): the same at any t1.
  const GaitSchedule walk(library(), "static_walk", 0.0);
  for (double t1 = 0.05; t1 < 5.0; t1 += 0.07) {
    const ModeSchedule m = walk.modeSchedule(t1 - 1.0 < 0 ? 0.0 : t1 - 1.0, t1);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegPhase phase = m.legPhaseAt(leg, t1);
      if (!phase.in_contact) {
        EXPECT_TRUE(phase.hasStart() && phase.hasEnd()) << t1;
        EXPECT_NEAR(phase.end_time - phase.start_time, 0.3, 1e-9) << t1;
      }
    }
  }
}

TEST(GaitSchedule, PawupSwingHasAnOpenEnd) {
  GaitSchedule schedule(library(), "stance", 0.0);
  schedule.requestGait("pawup", 0.1);  // LF lifts at 0.5 and never lands
  const ModeSchedule modes = schedule.modeSchedule(3.0, 4.0);
  const LegPhase lf = modes.legPhaseAt(kLF, 3.5);
  EXPECT_FALSE(lf.in_contact);
  EXPECT_NEAR(lf.start_time, 0.5, 1e-12);
  EXPECT_FALSE(lf.hasEnd());
  EXPECT_TRUE(modes.legPhaseAt(kRF, 3.5).in_contact);
}

TEST(GaitSchedule, LongRunsStayCheapAndAllocationFree) {
  GaitSchedule schedule(library(), "stance", 0.0);
  schedule.requestGait("trot", 0.1);
  ModeSchedule modes;
  schedule.modeSchedule(0.0, 1.0, &modes);  // reserves
  AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    const double t0 = 3600.0 + 0.01 * k;  // an hour later
    schedule.modeSchedule(t0, t0 + 1.0, &modes);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GE(modes.numEvents(), 3);
}

TEST(GaitSchedule, MatchesPointQueriesForEveryGaitAndSwitch) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> request(0.0, 3.0);
  for (const Gait& from : library().gaits()) {
    for (const Gait& to : library().gaits()) {
      GaitSchedule schedule(library(), from.name(), 0.0);
      schedule.requestGait(to.name(), request(rng));
      const double t0 = request(rng);
      const ModeSchedule modes = schedule.modeSchedule(t0, t0 + 1.0);
      for (int i = 0; i <= 320; ++i) {
        const double t = t0 + 0.0031 * i;
        if (nearEvent(modes, t)) continue;  // tolerance semantics differ there (see above)
        ASSERT_EQ(modes.contactFlagsAt(t), schedule.contactFlagsAt(t))
            << from.name() << " -> " << to.name() << " t = " << t;
      }
      // A swing in progress at t0 has its lift-off in the schedule.
      for (int leg = 0; leg < kNumLegs; ++leg) {
        const LegPhase phase = modes.legPhaseAt(leg, t0);
        if (!phase.in_contact) {
          EXPECT_TRUE(phase.hasStart()) << from.name() << " -> " << to.name();
        }
      }
    }
  }
}

TEST(GaitSchedule, RejectsBadRequests) {
  GaitSchedule schedule(library(), "trot", 1.0);
  EXPECT_THROW(schedule.requestGait("gallop", 2.0), std::invalid_argument);
  EXPECT_THROW(schedule.requestGait("pace", 0.5), std::invalid_argument);
  EXPECT_THROW(GaitSchedule(library(), "gallop", 0.0), std::invalid_argument);
  EXPECT_THROW(schedule.modeSchedule(2.0, 1.0), std::invalid_argument);
  EXPECT_THROW(GaitSchedule(library(), "trot", 0.0, -0.1), std::invalid_argument);
  EXPECT_THROW(GaitSchedule(library(), "trot", 0.0, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
