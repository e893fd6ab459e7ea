// Checks on received samples (issue 7): what is dropped, and as what.
#include <gtest/gtest.h>

#include <limits>

#include "platoon/core/sample_checks.hpp"

namespace platoon::core {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(SampleChecks, BsmUnknownSenderNonFiniteReplayedAndOutOfWindow) {
  EXPECT_FALSE(check_bsm({2, 10, 1.0, 2.0, 0.0}, 5, 10, 2));
  EXPECT_FALSE(check_bsm({2, 12, 1.0, 2.0, 0.0}, 5, 10, 2)) << "two steps ahead is in the window";
  EXPECT_EQ(check_bsm({5, 10, 1.0, 2.0, 0.0}, 5, 10, 2), Rejection::UnknownId);
  EXPECT_EQ(check_bsm({2, 10, kNan, 2.0, 0.0}, 5, 10, 2), Rejection::NonFinite);
  EXPECT_EQ(check_bsm({2, 10, 1.0, kInf, 0.0}, 5, 10, 2), Rejection::NonFinite);
  EXPECT_EQ(check_bsm({2, 10, 1.0, 2.0, -kInf}, 5, 10, 2), Rejection::NonFinite);
  EXPECT_EQ(check_bsm({2, 9, 1.0, 2.0, 0.0}, 5, 10, 2), Rejection::Replayed);
  EXPECT_EQ(check_bsm({2, 13, 1.0, 2.0, 0.0}, 5, 10, 2), Rejection::OutOfWindow);
}

TEST(SampleChecks, FrameContentsAreCheckedBeforeItsStep) {
  const RxContent good{7, RadarMeasurement{25.0, 0.1}, {BsmInfo{0, 6, 50.0, 20.0, 0.0}}};
  EXPECT_FALSE(check_frame(good, 2, 5, 7));
  RxContent nan_radar = good;
  nan_radar.radar->gap_m = kNan;
  nan_radar.step = 0;  // also replayed: counted as what is wrong inside
  EXPECT_EQ(check_frame(nan_radar, 2, 5, 7), Rejection::NonFinite);
  RxContent stranger = good;
  stranger.delivered.push_back(BsmInfo{9, 6, 0.0, 0.0, 0.0});
  EXPECT_EQ(check_frame(stranger, 2, 5, 7), Rejection::UnknownId);
  RxContent self = good;
  self.delivered.push_back(BsmInfo{2, 6, 0.0, 0.0, 0.0});
  EXPECT_EQ(check_frame(self, 2, 5, 7), Rejection::UnknownId) << "its own BSM is never delivered";
  RxContent future = good;
  future.delivered[0].step = 8;
  EXPECT_EQ(check_frame(future, 2, 5, 7), Rejection::OutOfWindow);
  RxContent blind = good;
  blind.radar.reset();
  EXPECT_EQ(check_frame(blind, 2, 5, 7), Rejection::Malformed) << "a follower needs its radar";
  blind.delivered[0].sender = 1;
  EXPECT_FALSE(check_frame(blind, 0, 5, 7)) << "the leader has none";
  EXPECT_EQ(check_frame(good, 2, 5, 8), Rejection::Replayed);
  EXPECT_EQ(check_frame(good, 2, 5, 6), Rejection::OutOfWindow);
}

TEST(SampleChecks, StateUnknownVehicleNonFiniteAndReplayed) {
  EXPECT_FALSE(check_state({3, 1, 0.0, 20.0, 0.0, 0.1}, 5, std::nullopt));
  EXPECT_FALSE(check_state({3, 1, 0.0, 20.0, 0.0, 0.1}, 5, 2u));
  EXPECT_EQ(check_state({3, 7, 0.0, 20.0, 0.0, 0.1}, 5, std::nullopt), Rejection::UnknownId);
  EXPECT_EQ(check_state({3, 1, 0.0, 20.0, 0.0, kNan}, 5, std::nullopt), Rejection::NonFinite);
  EXPECT_EQ(check_state({3, 1, 0.0, 20.0, 0.0, 0.1}, 5, 3u), Rejection::Replayed);
}

TEST(SampleChecks, CountersCountEachKind) {
  RejectionCounters c;
  for (Rejection r : {Rejection::NonFinite, Rejection::UnknownId, Rejection::UnknownId,
                      Rejection::Replayed, Rejection::OutOfWindow, Rejection::Malformed}) {
    c.count(r);
  }
  EXPECT_EQ(c.total(), 6u);
  EXPECT_EQ(c.to_string(), "non-finite 1 unknown id 2 replayed 1 out of window 1 malformed 1");
}

}  // namespace
}  // namespace platoon::core
