#include <gtest/gtest.h>

#include "../../support/fault_table.hpp"
#include "platoon/can/counter.hpp"

using namespace platoon::can;

TEST(RollingCounter, WrapsAtSixteen) {
  RollingCounter c;
  for (unsigned i = 0; i < 40; ++i) EXPECT_EQ(c.next(), i % 16);
}

TEST(CounterCheck, AcceptsSequenceAcrossTheWrap) {
  CounterCheck check;
  EXPECT_EQ(check.check(14), CounterResult::Initial);
  EXPECT_EQ(check.check(15), CounterResult::Ok);
  EXPECT_EQ(check.check(0), CounterResult::Ok);
  EXPECT_EQ(check.check(1), CounterResult::Ok);
}

TEST(CounterCheck, RepeatedIsRejectedGapsCountedBigJumpRejected) {
  platoon::test::FaultRow fault_row("CAN frame with a stuck or jumping rolling counter",
                                    "the same counter twice, a gap, a big jump",
                                    "repeat and big jump rejected, gaps counted", "refused");
  CounterCheck check(3);
  check.check(5);
  EXPECT_EQ(check.check(5), CounterResult::Repeated);
  EXPECT_FALSE(CounterCheck::accepted(CounterResult::Repeated));
  EXPECT_EQ(check.check(8), CounterResult::OkSomeLost);  // 6 and 7 lost
  EXPECT_EQ(check.last_lost(), 2u);
  EXPECT_EQ(check.check(15), CounterResult::WrongSequence);
  EXPECT_FALSE(CounterCheck::accepted(CounterResult::WrongSequence));
  EXPECT_EQ(check.check(0), CounterResult::Ok);              // resynchronised on 15
  EXPECT_EQ(check.check(15), CounterResult::WrongSequence);  // going back is a jump of 15
}
