#include "legged_nmpc/ocp/gait/mode_schedule.h"

#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.h"

namespace legged_nmpc {
namespace {

using testing::AllocationCounter;
constexpr int kLF = 0, kRF = 1, kLH = 2, kRH = 3;
const ContactFlags kLfRh = ContactFlags::parse("LF_RH");
const ContactFlags kRfLh = ContactFlags::parse("RF_LH");

// Two trot cycles: STANCE until 0, then LF_RH / RF_LH every 0.35 s, STANCE from 1.4.
ModeSchedule twoTrotCycles() {
  return ModeSchedule({0.0, 0.35, 0.7, 1.05, 1.4},
                      {ContactFlags::stance(), kLfRh, kRfLh, kLfRh, kRfLh,
                       ContactFlags::stance()});
}

TEST(ModeSchedule, DefaultIsStanceForever) {
  const ModeSchedule schedule;
  EXPECT_EQ(schedule.numEvents(), 0);
  EXPECT_EQ(schedule.contactFlagsAt(-1e9), ContactFlags::stance());
  EXPECT_EQ(schedule.contactFlagsAt(1e9), ContactFlags::stance());
  const LegPhase phase = schedule.legPhaseAt(kLF, 0.0);
  EXPECT_TRUE(phase.in_contact);
  EXPECT_FALSE(phase.hasStart());
  EXPECT_FALSE(phase.hasEnd());
}

TEST(ModeSchedule, ContactFlagsAreRightContinuous) {
  const ModeSchedule schedule = twoTrotCycles();
  EXPECT_EQ(schedule.contactFlagsAt(-0.1), ContactFlags::stance());
  EXPECT_EQ(schedule.contactFlagsAt(0.0), kLfRh);
  EXPECT_EQ(schedule.contactFlagsAt(0.1), kLfRh);
  EXPECT_EQ(schedule.contactFlagsAt(0.35), kRfLh);
  EXPECT_EQ(schedule.contactFlagsAt(0.4), kRfLh);
  EXPECT_EQ(schedule.contactFlagsAt(0.8), kLfRh);
  EXPECT_EQ(schedule.contactFlagsAt(1.4), ContactFlags::stance());
  EXPECT_TRUE(schedule.inContact(kLF, 0.1));
  EXPECT_FALSE(schedule.inContact(kRF, 0.1));
  EXPECT_EQ(schedule.modeIndexAt(0.35), 2);
}

TEST(ModeSchedule, SwitchTimesInAClosedWindow) {
  const ModeSchedule schedule = twoTrotCycles();
  EXPECT_EQ(schedule.switchTimes(0.35, 1.05), (std::vector<double>{0.35, 0.7, 1.05}));
  EXPECT_EQ(schedule.switchTimes(0.36, 1.04), (std::vector<double>{0.7}));
  EXPECT_TRUE(schedule.switchTimes(1.5, 3.0).empty());
  std::vector<double> out;
  out.reserve(8);
  AllocationCounter counter;
  schedule.switchTimes(-1.0, 2.0, &out);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(out.size(), 5u);
}

TEST(ModeSchedule, EqualConsecutiveModesAreMerged) {
  ModeSchedule schedule(kLfRh);
  schedule.appendEvent(0.5, kLfRh);  // no switch
  schedule.appendEvent(1.0, kRfLh);
  EXPECT_EQ(schedule.numEvents(), 1);
  EXPECT_EQ(schedule.event_times(), (std::vector<double>{1.0}));
  const ModeSchedule merged({0.1, 0.2}, {kLfRh, kLfRh, kRfLh});
  EXPECT_EQ(merged.event_times(), (std::vector<double>{0.2}));
}

TEST(ModeSchedule, RejectsBadInput) {
  EXPECT_THROW(ModeSchedule({0.0, 1.0}, {kLfRh, kRfLh}), std::invalid_argument);
  EXPECT_THROW(ModeSchedule({1.0, 1.0}, {kLfRh, kRfLh, kLfRh}), std::invalid_argument);
  EXPECT_THROW(ModeSchedule({1.0, 0.5}, {kLfRh, kRfLh, kLfRh}), std::invalid_argument);
  ModeSchedule schedule;
  EXPECT_THROW(schedule.appendEvent(std::nan(""), kLfRh), std::invalid_argument);
}

TEST(ModeSchedule, LegPhasesSpanConsecutiveModesOfTheSameFlag) {
  const ModeSchedule schedule = twoTrotCycles();
  // RF: stance since −∞ until 0, swing [0, 0.35), stance [0.35, 0.7), ...
  LegPhase rf = schedule.legPhaseAt(kRF, 0.1);
  EXPECT_FALSE(rf.in_contact);
  EXPECT_DOUBLE_EQ(rf.start_time, 0.0);
  EXPECT_DOUBLE_EQ(rf.end_time, 0.35);
  rf = schedule.legPhaseAt(kRF, -5.0);
  EXPECT_TRUE(rf.in_contact);
  EXPECT_FALSE(rf.hasStart());
  EXPECT_DOUBLE_EQ(rf.end_time, 0.0);
  // LF: in contact from −∞ to 0.35 (STANCE then LF_RH form one stance phase).
  LegPhase lf = schedule.legPhaseAt(kLF, 0.2);
  EXPECT_TRUE(lf.in_contact);
  EXPECT_FALSE(lf.hasStart());
  EXPECT_DOUBLE_EQ(lf.end_time, 0.35);
  lf = schedule.legPhaseAt(kLF, 0.35);  // a swing starts exactly here
  EXPECT_FALSE(lf.in_contact);
  EXPECT_DOUBLE_EQ(lf.start_time, 0.35);
  EXPECT_DOUBLE_EQ(lf.end_time, 0.7);
  // RH in the last swing [1.05, 1.4), then stance forever.
  const LegPhase rh = schedule.legPhaseAt(kRH, 1.5);
  EXPECT_TRUE(rh.in_contact);
  EXPECT_DOUBLE_EQ(rh.start_time, 1.4);
  EXPECT_FALSE(rh.hasEnd());
  EXPECT_DOUBLE_EQ(schedule.nextLiftoffTime(kLH, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(schedule.nextLiftoffTime(kLH, 0.1), 0.7);
  EXPECT_DOUBLE_EQ(schedule.nextTouchdownTime(kLH, 0.1), 0.35);
  EXPECT_TRUE(std::isinf(schedule.nextLiftoffTime(kLH, 1.5)));
}

TEST(ModeSchedule, QueriesAndRebuildingAllocateNothing) {
  ModeSchedule schedule = twoTrotCycles();
  schedule.reserve(16);
  AllocationCounter counter;
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double t = -0.5 + 0.02 * i;
    sum += schedule.contactFlagsAt(t).numStance();
    sum += schedule.legPhaseAt(i % 4, t).in_contact ? 1.0 : 0.0;
  }
  schedule.reset(ContactFlags::stance());
  for (int k = 0; k < 10; ++k) schedule.appendEvent(0.35 * k, k % 2 ? kRfLh : kLfRh);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(sum, 0.0);
  EXPECT_EQ(schedule.numEvents(), 10);
}

}  // namespace
}  // namespace legged_nmpc
