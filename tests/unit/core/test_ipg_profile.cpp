#include <gtest/gtest.h>

#include <stdexcept>

#include "platoon/core/ipg_profile.hpp"

namespace platoon::core {
namespace {

IpgProfile profile_at(std::initializer_list<double> distances) {
  IpgProfile p;
  for (double d : distances)
    p.tables.push_back(
        IpgTable{d, Eigen::MatrixXd::Identity(kIpgStates, kIpgStates), Eigen::VectorXd()});
  return p;
}

TEST(IpgProfile, NearestDistanceTiesToShorter) {
  const IpgProfile p = profile_at({50.0, 100.0, 200.0});
  EXPECT_EQ(p.nearest(0.0).distance_m, 50.0);
  EXPECT_EQ(p.nearest(74.9).distance_m, 50.0);
  EXPECT_EQ(p.nearest(75.0).distance_m, 50.0);  // tie
  EXPECT_EQ(p.nearest(75.1).distance_m, 100.0);
  EXPECT_EQ(p.nearest(150.0).distance_m, 100.0);  // tie
  EXPECT_EQ(p.nearest(151.0).distance_m, 200.0);
  EXPECT_EQ(p.nearest(5000.0).distance_m, 200.0);
  EXPECT_EQ(&p.nearest(120.0), &p.tables[1]);
}

TEST(IpgProfile, SingleAndEmpty) {
  const IpgProfile one = profile_at({300.0});
  EXPECT_EQ(one.nearest(0.0).distance_m, 300.0);
  EXPECT_THROW(IpgProfile{}.nearest(10.0), std::logic_error);
}

}  // namespace
}  // namespace platoon::core
