#include <gtest/gtest.h>

#include <stdexcept>

#include "platoon/core/leader_profile.hpp"
#include "platoon/core/vehicle.hpp"

namespace platoon::core {
namespace {

TEST(LeaderProfile, PaperDefault) {
  const LeaderProfile p = LeaderProfile::paper_default();
  ASSERT_EQ(p.waypoints().size(), 5u);
  EXPECT_EQ(p.initial_speed(), 20.0);
  EXPECT_EQ(p.speed_at(-1.0), 20.0);
  EXPECT_EQ(p.speed_at(5.0), 20.0);
  EXPECT_DOUBLE_EQ(p.speed_at(15.0), 17.5);
  EXPECT_EQ(p.speed_at(20.0), 15.0);
  EXPECT_EQ(p.speed_at(25.0), 15.0);
  EXPECT_DOUBLE_EQ(p.speed_at(37.5), 20.0);
  EXPECT_EQ(p.speed_at(45.0), 25.0);
  EXPECT_EQ(p.speed_at(1000.0), 25.0);
}

TEST(LeaderProfile, CommandHitsNextSpeed) {
  const LeaderProfile p = LeaderProfile::paper_default();
  const double T = 0.1;
  PlantState s{0.0, p.initial_speed(), 0.0};
  for (int k = 0; k < 600; ++k) {
    const double t = k * T;
    s = step_plant(s, p.command(t, s.v_mps, T), T);
    ASSERT_NEAR(s.v_mps, p.speed_at(t + T), 1e-9) << k;
  }
  // Deceleration between 10 s and 20 s: -0.5 m/s^2.
  EXPECT_NEAR(p.command(12.0, p.speed_at(12.0), T), -0.5, 1e-9);
  // Off-profile speed is corrected in one step.
  EXPECT_NEAR(p.command(0.0, 19.0, T), 10.0, 1e-9);
}

TEST(LeaderProfile, SingleWaypointIsConstant) {
  const LeaderProfile p({{3.0, 12.0}});
  EXPECT_EQ(p.speed_at(0.0), 12.0);
  EXPECT_EQ(p.speed_at(100.0), 12.0);
  EXPECT_EQ(p.command(5.0, 12.0, 0.1), 0.0);
}

TEST(LeaderProfile, RejectsBadWaypoints) {
  EXPECT_THROW(LeaderProfile(std::vector<SpeedWaypoint>{}), std::invalid_argument);
  EXPECT_THROW(LeaderProfile({{0.0, 1.0}, {0.0, 2.0}}), std::invalid_argument);
  EXPECT_THROW(LeaderProfile({{1.0, 1.0}, {0.5, 2.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace platoon::core
