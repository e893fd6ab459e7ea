// The screen of `analyzer live`, fed with rows as they arrive.
#include <gtest/gtest.h>

#include "platoon/analyzer/live.hpp"

namespace platoon::analyzer {
namespace {

using O = core::LinkOutcome;

core::LinkRow link(std::uint32_t step, O outcome) {
  return {step, 0, 2, step, outcome, core::LossReason::None, 0, 50.0};
}

TEST(LiveView, ShowsTheNewestCompleteStepAndSpacingErrors) {
  LiveView view(20.0);
  std::vector<core::StateRow> rows = {{0, 0, 100.0, 20.0, 0.0, 0.0},
                                      {0, 1, 79.5, 20.0, 0.1, 0.0},
                                      {0, 2, 60.0, 19.0, 0.2, 0.0},
                                      {1, 0, 102.0, 20.0, 0.0, 0.0},
                                      {1, 2, 62.0, 19.0, 0.2, 0.0}};  // vehicle 1 not yet
  view.add_states(rows, 0);
  ASSERT_EQ(view.latest().size(), 3u);
  EXPECT_EQ(view.latest()[0].step, 0u);
  const std::string screen = view.render("status");
  EXPECT_NE(screen.find("  0.500\n"), std::string::npos) << screen;  // 100 - 79.5 - 20
  EXPECT_NE(screen.find(" -0.500\n"), std::string::npos) << screen;  // 79.5 - 60 - 20
  rows.push_back({1, 1, 81.0, 20.0, 0.0, 0.0});
  view.add_states(rows, 5);
  EXPECT_EQ(view.latest()[1].step, 1u);
}

TEST(LiveView, CountsDeliveryRatioAndInterPacketGapsPerLink) {
  LiveView view(std::nullopt);
  // Delivered at 0, 1, 4 (gaps 1, 3), unmodeled at 5, delivered at 6 (no
  // gap across the unknown), 7 (gap 1), 20 (gap 13: the ">1000 ms" bin).
  std::vector<core::LinkRow> rows;
  for (std::uint32_t k = 0; k <= 20; ++k) {
    const bool delivered = k == 0 || k == 1 || k == 4 || k == 6 || k == 7 || k == 20;
    rows.push_back(link(k, k == 5 ? O::Unmodeled : delivered ? O::Delivered : O::Erased));
  }
  view.add_links(rows, 0);
  const LiveView::LinkStats& s = view.links().at({0, 2});
  EXPECT_EQ(s.tx, 21u);
  EXPECT_EQ(s.delivered, 6u);
  EXPECT_EQ(s.unmodeled, 1u);
  EXPECT_EQ(s.gaps[0], 2u);   // 100 ms
  EXPECT_EQ(s.gaps[2], 1u);   // 300 ms
  EXPECT_EQ(s.gaps[10], 1u);  // > 1000 ms
  EXPECT_NE(view.render("x").find("0->2"), std::string::npos);
}

}  // namespace
}  // namespace platoon::analyzer
