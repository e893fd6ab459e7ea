// Pieces of the platoon CLI that need no running platoon: target parsing of
// `platoon inject` and the profile browser.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "platoon/core/channel_config.hpp"
#include "platoon/launcher/inject.hpp"
#include "platoon/launcher/profiles_browser.hpp"

namespace platoon::launcher {
namespace {

TEST(InjectTargets, ParseLinksAndDistanceBands) {
  const core::ProfileTarget link = parse_link_target("2:4");
  EXPECT_EQ(link.scope, core::ProfileTarget::Scope::Link);
  EXPECT_EQ(link.sender, 2u);
  EXPECT_EQ(link.receiver, 4u);
  const core::ProfileTarget band = parse_distance_target("100:250.5");
  EXPECT_EQ(band.scope, core::ProfileTarget::Scope::Distance);
  EXPECT_DOUBLE_EQ(band.min_m, 100.0);
  EXPECT_DOUBLE_EQ(band.max_m, 250.5);
  for (const char* bad : {"2", "2:", ":4", "a:4", "2:4x", "-1:3", "70000:1"}) {
    EXPECT_THROW(parse_link_target(bad), std::invalid_argument) << bad;
  }
  for (const char* bad : {"300:100", "-5:10", "1:nan", "1:inf", "x:2"}) {
    EXPECT_THROW(parse_distance_target(bad), std::invalid_argument) << bad;
  }
}

TEST(ProfilesBrowser, ListsTheLibraryAndShowsATable) {
  const std::string list = list_profiles(PLATOON_SOURCE_DIR "/profiles");
  for (const char* name : {"low-base.textproto", "low-cc.textproto", "medium-base.textproto",
                           "medium-cc.textproto", "high-base.textproto", "high-cc.textproto"}) {
    EXPECT_NE(list.find(name), std::string::npos) << name;
  }
  EXPECT_NE(list.find("25..700 m (28)"), std::string::npos) << list;
  const std::string shown = show_profile(PLATOON_SOURCE_DIR "/profiles/high-cc.textproto", 180.0);
  EXPECT_NE(shown.find("distance 175 m"), std::string::npos) << "nearest table" << shown;
  EXPECT_EQ(shown.find("distance 200 m"), std::string::npos);
  EXPECT_NE(shown.find("stationary"), std::string::npos);
  EXPECT_EQ(shown.find("overflow state"), std::string::npos) << "a truncated table has none";
  EXPECT_THROW(show_profile(PLATOON_SOURCE_DIR "/profiles/nope.textproto", std::nullopt),
               core::ConfigError);
}

// An overflow table's last state is a gap longer than the grid: its mean
// length is part of the table (without it the chain's delivery ratio is
// unknown), so it is shown, and the simulated rate it reproduces beside the
// chain's.
TEST(ProfilesBrowser, ShowsTheOverflowStatesMeanGap) {
  const char* file = PLATOON_SOURCE_DIR "/profiles/overflow/high-cc.textproto";
  const core::IpgProfile profile = core::load_profile(file);
  const core::IpgTable& table = profile.nearest(500.0);
  ASSERT_TRUE(table.overflow());
  const std::string shown = show_profile(file, 500.0);
  EXPECT_NE(shown.find(fmt::format("overflow state: mean gap {:g} steps ({:g} ms)",
                                   table.overflow_mean_gap, table.overflow_mean_gap * 100.0)),
            std::string::npos)
      << shown;
  EXPECT_NE(shown.find(fmt::format("(simulated {:.4f})", table.simulated_pdr)), std::string::npos)
      << shown;
  EXPECT_NE(shown.find(fmt::format(">{:g}", 10 * 100.0)), std::string::npos) << shown;
}

}  // namespace
}  // namespace platoon::launcher
