#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "platoon/core/topology.hpp"

namespace platoon::core {
namespace {

using Senders = std::vector<unsigned>;
using Links = std::vector<LinkId>;

TEST(Topology, AplfFiveVehiclesBitOrder) {
  EXPECT_EQ(comm_links(Topology::APLF, 5), (Links{{0, 2}, {0, 3}, {1, 3}, {0, 4}, {1, 4}, {2, 4}}));
}

TEST(Topology, AplfSenders) {
  EXPECT_EQ(comm_senders(Topology::APLF, 0), Senders{});
  EXPECT_EQ(comm_senders(Topology::APLF, 1), Senders{});  // radar only
  EXPECT_EQ(comm_senders(Topology::APLF, 2), Senders{0});
  EXPECT_EQ(comm_senders(Topology::APLF, 6), (Senders{0, 1, 2, 3, 4}));
  for (unsigned n = 2; n < 20; ++n)
    EXPECT_EQ(comm_links(Topology::APLF, n).size(), (n - 1) * (n - 2) / 2) << n;
}

TEST(Topology, OtherTopologies) {
  for (unsigned i = 0; i < 10; ++i) EXPECT_EQ(comm_senders(Topology::PF, i), Senders{});
  EXPECT_TRUE(comm_links(Topology::PF, 8).empty());

  EXPECT_EQ(comm_senders(Topology::PLF, 1), Senders{});  // leader is the predecessor
  EXPECT_EQ(comm_senders(Topology::PLF, 2), Senders{0});
  EXPECT_EQ(comm_links(Topology::PLF, 5), (Links{{0, 2}, {0, 3}, {0, 4}}));

  EXPECT_EQ(comm_senders(Topology::TPF, 1), Senders{});
  EXPECT_EQ(comm_senders(Topology::TPF, 4), Senders{2});
  EXPECT_EQ(comm_links(Topology::TPF, 5), (Links{{0, 2}, {1, 3}, {2, 4}}));
  EXPECT_TRUE(comm_links(Topology::TPF, 2).empty());
}

TEST(Topology, Names) {
  EXPECT_EQ(std::string(to_string(Topology::APLF)), "APLF");
  EXPECT_EQ(std::string(to_string(Topology::PF)), "PF");
  EXPECT_EQ(std::string(to_string(Topology::PLF)), "PLF");
  EXPECT_EQ(std::string(to_string(Topology::TPF)), "TPF");
}

}  // namespace
}  // namespace platoon::core
