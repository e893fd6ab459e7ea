// Dense reference on the paper's N = 5 APLF platoon (label "slow"): the
// explicit S is 4096 x 4096 for the error dynamics.
#include <gtest/gtest.h>

#include "platoon/analyzer/platoon_model.hpp"
#include "platoon/analyzer/second_moment.hpp"

namespace platoon::analyzer {
namespace {

TEST(SlowDense, FiveVehicleErrorDynamicsOperatorEqualsDenseS) {
  CommGraph g = CommGraph::from_topology(Topology::APLF, 5);
  std::vector<LinkChain> links;
  for (std::size_t l = 0; l < g.comm_links().size(); ++l)
    links.push_back(gilbert_chain({0.1 + 0.1 * double(l), 0.9 - 0.1 * double(l), 0.8 - 0.1 * double(l),
                                   0.2 + 0.1 * double(l)}));
  // Gains where the followers with links set rho(S), not the radar floor.
  const PlatoonModel m{std::move(g), {40.0, 4.0, 0.1}, std::move(links), Dynamics::Error};
  const Mjls full = full_platoon_mjls(m);
  const Eigen::MatrixXd s = dense_second_moment_matrix(full);
  ASSERT_EQ(s.rows(), 4096);
  const double reference = spectral_radius(s);
  EXPECT_NEAR(analyze_platoon(m).rho_s, reference, 1e-8 * reference);
  EXPECT_NEAR(second_moment_radius(full).rho, reference, 1e-8 * reference);
}

}  // namespace
}  // namespace platoon::analyzer
