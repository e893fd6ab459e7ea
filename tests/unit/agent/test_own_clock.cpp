// When a realtime agent drives on its own clock, with time passed in.
#include <gtest/gtest.h>

#include "platoon/agent/own_clock.hpp"

namespace platoon::agent {
namespace {

using namespace std::chrono_literals;
using T = OwnClock::Clock::time_point;

TEST(OwnClock, NotBeforeTheEmulatorsClockRuns) {
  const T t0{};
  OwnClock clock(100ms, false, t0);
  EXPECT_FALSE(clock.due(t0 + 10s)) << "the emulator may still be discovering the others";
  clock.on_frame(t0 + 10s);
  EXPECT_FALSE(clock.started());
  EXPECT_FALSE(clock.due(t0 + 12s)) << "its second step waits for every agent's answer";
  clock.on_frame(t0 + 12s);
  EXPECT_TRUE(clock.started());
  EXPECT_FALSE(clock.due(t0 + 12s + 150ms));
  EXPECT_TRUE(clock.due(t0 + 12s + 151ms)) << "1.5 steps without a frame";
}

TEST(OwnClock, StepsEveryPeriodUntilFramesComeBack) {
  const T t0{};
  OwnClock clock(100ms, true, t0);
  ASSERT_TRUE(clock.due(t0 + 160ms));
  EXPECT_TRUE(clock.stepped()) << "the first own-clock step starts the stretch";
  EXPECT_TRUE(clock.on_own_clock());
  EXPECT_FALSE(clock.due(t0 + 200ms)) << "next one a period later";
  EXPECT_TRUE(clock.due(t0 + 260ms));
  EXPECT_FALSE(clock.stepped()) << "still the same stretch";
  EXPECT_TRUE(clock.on_frame(t0 + 300ms)) << "a frame ends it";
  EXPECT_FALSE(clock.on_own_clock());
}

TEST(OwnClock, NextDueIsTheFirstInstantDueHolds) {
  const T t0{};
  OwnClock clock(100ms, false, t0);
  EXPECT_FALSE(clock.next_due()) << "nothing falls due before the emulator's clock runs";
  clock.on_frame(t0 - 1s);
  EXPECT_FALSE(clock.next_due());
  clock.on_frame(t0);
  ASSERT_TRUE(clock.next_due());
  const T due = *clock.next_due();
  EXPECT_FALSE(clock.due(due - 1ns));
  EXPECT_TRUE(clock.due(due));
  clock.stepped();
  EXPECT_EQ(*clock.next_due(), due + 100ms) << "then one period later";
}

TEST(OwnClock, ALateFrameRestartsTheSilence) {
  const T t0{};
  OwnClock clock(100ms, true, t0);
  clock.heard(t0 + 140ms);
  EXPECT_FALSE(clock.due(t0 + 200ms));
  EXPECT_TRUE(clock.silent_for(t0 + 31s, 30s));
}

// What the own-clock warning reports: the time since the last frame, then
// since the own-clock step's nominal time.
TEST(OwnClock, SilenceCountsFromTheLastFrameThenFromTheOwnStep) {
  const T t0{};
  OwnClock clock(100ms, true, t0);
  clock.on_frame(t0 + 100ms);
  EXPECT_EQ(clock.silence(t0 + 251ms), 151ms);
  clock.stepped();
  EXPECT_EQ(clock.silence(t0 + 251ms), 51ms);
}

}  // namespace
}  // namespace platoon::agent
