#include <gtest/gtest.h>

#include "platoon/emulator/tick_jitter.hpp"

namespace platoon::emulator {
namespace {

TEST(TickJitter, ReportsQuantilesOfHowLateTicksWereServed) {
  TickJitter j;
  EXPECT_EQ(j.report(), "no ticks");
  for (int ms = 1; ms <= 100; ++ms)
    j.note(static_cast<std::uint32_t>(ms + 10), std::chrono::milliseconds(ms));
  EXPECT_EQ(j.report(),
            "p50 50.000 ms p99 99.000 ms max 100.000 ms over 100 ticks; latest at steps 110 "
            "(100.000 ms), 109 (99.000 ms), 108 (98.000 ms), 107 (97.000 ms), 106 (96.000 ms)");
}

TEST(TickJitter, NamesTheLatestStepsTiesInTheOrderNoted) {
  TickJitter j;
  j.note(3, std::chrono::microseconds(200));
  j.note(4, std::chrono::microseconds(900));
  j.note(5, std::chrono::microseconds(200));
  EXPECT_EQ(j.report(),
            "p50 0.200 ms p99 0.200 ms max 0.900 ms over 3 ticks; latest at steps 4 (0.900 ms), 3 "
            "(0.200 ms), 5 (0.200 ms)");
}

}  // namespace
}  // namespace platoon::emulator
