#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "platoon/core/controller.hpp"
#include "platoon/core/rng.hpp"
#include "platoon/core/topology.hpp"
#include "platoon/core/vehicle.hpp"

namespace platoon::core {
namespace {

BsmInfo bsm(unsigned sender, std::uint32_t step, double x, double v, double a) {
  return BsmInfo{sender, step, x, v, a};
}

// ------------------------------------------------------------ NeighborTable --

TEST(NeighborTable, KeepsNewestIgnoresOlderAndDuplicate) {
  NeighborTable table(4);
  const ControllerParams params;
  EXPECT_TRUE(table.update(bsm(1, 5, 10.0, 20.0, 0.0)));
  EXPECT_FALSE(table.update(bsm(1, 5, 99.0, 99.0, 0.0)));  // duplicate step
  EXPECT_FALSE(table.update(bsm(1, 4, 98.0, 98.0, 0.0)));  // older
  auto e = table.estimate(1, 5, params, 0.1);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->sender, 1u);
  EXPECT_EQ(e->x_m, 10.0);
  EXPECT_EQ(e->v_mps, 20.0);
  EXPECT_TRUE(table.update(bsm(1, 6, 12.0, 21.0, 0.0)));
  e = table.estimate(1, 6, params, 0.1);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->x_m, 12.0);
  EXPECT_EQ(e->v_mps, 21.0);
}

TEST(NeighborTable, UnknownSenderAndForget) {
  NeighborTable table(3);
  const ControllerParams params;
  EXPECT_FALSE(table.estimate(0, 0, params, 0.1));       // nothing received
  EXPECT_FALSE(table.update(bsm(3, 0, 1.0, 1.0, 0.0)));  // no such vehicle
  EXPECT_FALSE(table.estimate(3, 0, params, 0.1));
  ASSERT_TRUE(table.update(bsm(0, 2, 1.0, 1.0, 0.0)));
  EXPECT_TRUE(table.estimate(0, 2, params, 0.1));
  EXPECT_FALSE(table.estimate(0, 1, params, 0.1));  // from the future
  table.forget(0);
  EXPECT_FALSE(table.estimate(0, 2, params, 0.1));
  // After forgetting, an older BSM is accepted again.
  EXPECT_TRUE(table.update(bsm(0, 1, 1.0, 1.0, 0.0)));
}

TEST(NeighborTable, ExtrapolatesWithConstantAcceleration) {
  NeighborTable table(3);
  ControllerParams params;
  params.stale_policy = StalePolicy::Extrapolate;
  const double T = 0.1;
  ASSERT_TRUE(table.update(bsm(2, 10, 100.0, 20.0, -1.5)));
  for (std::uint32_t m = 1; m <= 10; ++m) {
    const auto e = table.estimate(2, 10 + m, params, T);
    ASSERT_TRUE(e) << m;
    const double dt = m * T;
    EXPECT_NEAR(e->x_m, 100.0 + 20.0 * dt - 0.75 * dt * dt, 1e-12) << m;
    EXPECT_NEAR(e->v_mps, 20.0 - 1.5 * dt, 1e-12) << m;
  }
}

TEST(NeighborTable, ObsoleteAfterHorizon) {
  NeighborTable table(2);
  ControllerParams params;
  params.obsolete_after_s = 1.0;
  const double T = 0.1;
  ASSERT_TRUE(table.update(bsm(0, 0, 0.0, 20.0, 0.0)));
  EXPECT_TRUE(table.estimate(0, 10, params, T));   // 10 * 0.1 = 1.0 s: still usable
  EXPECT_FALSE(table.estimate(0, 11, params, T));  // 1.1 s: obsolete, absent
  EXPECT_FALSE(table.estimate(0, 1000, params, T));
  params.obsolete_after_s = 0.25;
  EXPECT_TRUE(table.estimate(0, 2, params, T));
  EXPECT_FALSE(table.estimate(0, 3, params, T));
}

TEST(NeighborTable, DropPolicyOnlyFresh) {
  NeighborTable table(2);
  ControllerParams params;
  params.stale_policy = StalePolicy::Drop;
  ASSERT_TRUE(table.update(bsm(0, 7, 5.0, 20.0, 1.0)));
  const auto fresh = table.estimate(0, 7, params, 0.1);
  ASSERT_TRUE(fresh);
  EXPECT_EQ(fresh->x_m, 5.0);
  EXPECT_EQ(fresh->v_mps, 20.0);
  EXPECT_FALSE(table.estimate(0, 8, params, 0.1));
  EXPECT_FALSE(table.estimate(0, 9, params, 0.1));
}

// ------------------------------------------------------- consensus_command --

TEST(Consensus, HandComputed) {
  ControllerParams params;  // kp 0.5, kd 1, APLF
  const PlantState own{-50.0, 20.0, 0.0};
  const RadarMeasurement radar{24.0, 0.5};  // 1 m short, closing at 0.5 m/s
  const std::vector<NeighborEstimate> neighbors = {{0, 1.0, 21.0}};
  // radar: 0.5 * (24 - 25) + 1 * 0.5 = 0
  // leader: 0.5 * ((1 + 50) - 2 * 25) + 1 * (21 - 20) = 1.5
  EXPECT_DOUBLE_EQ(consensus_command(2, own, radar, neighbors, params, 25.0), 1.5);
  EXPECT_DOUBLE_EQ(consensus_command(2, own, radar, {}, params, 25.0), 0.0);
  params.kp = 2.0;
  params.kd = 0.0;
  EXPECT_DOUBLE_EQ(consensus_command(2, own, radar, neighbors, params, 25.0), -2.0 + 2.0);
}

TEST(Consensus, IgnoresSendersOutsideTopology) {
  ControllerParams params;
  params.topology = Topology::PF;
  const PlantState own{-50.0, 20.0, 0.0};
  const RadarMeasurement radar{25.0, 0.0};
  const std::vector<NeighborEstimate> neighbors = {{0, 10.0, 30.0}};
  EXPECT_EQ(consensus_command(2, own, radar, neighbors, params, 25.0), 0.0);
  params.topology = Topology::TPF;  // vehicle 3 listens to 1 only
  const std::vector<NeighborEstimate> two = {{0, 10.0, 30.0}, {1, -25.0, 21.0}};
  const PlantState own3{-75.0, 20.0, 0.0};
  EXPECT_DOUBLE_EQ(consensus_command(3, own3, radar, two, params, 25.0), 1.0);
  EXPECT_THROW(consensus_command(0, own, radar, {}, params, 25.0), std::invalid_argument);
}

// --------------------------------------------------------------- closed loop --

// A(L) = [[I - Kp T^2/2 L, T I - Kd T^2/2 L], [-Kp T L, I - Kd T L]]
Eigen::MatrixXd closed_loop(const Eigen::MatrixXd& L, double kp, double kd, double T) {
  const Eigen::Index n = L.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd A(2 * n, 2 * n);
  A.topLeftCorner(n, n) = I - kp * T * T / 2 * L;
  A.topRightCorner(n, n) = T * I - kd * T * T / 2 * L;
  A.bottomLeftCorner(n, n) = -kp * T * L;
  A.bottomRightCorner(n, n) = I - kd * T * L;
  return A;
}

// Laplacian of one mode: radar edges i-1 -> i always, comm link l if bit l.
Eigen::MatrixXd laplacian(unsigned n, const std::vector<LinkId>& links, unsigned mode) {
  Eigen::MatrixXd adjacency = Eigen::MatrixXd::Zero(n, n);
  for (unsigned i = 1; i < n; ++i) adjacency(i, i - 1) = 1.0;
  for (std::size_t l = 0; l < links.size(); ++l)
    if ((mode >> l) & 1u) adjacency(links[l].receiver, links[l].sender) = 1.0;
  Eigen::MatrixXd L = -adjacency;
  for (unsigned i = 0; i < n; ++i) L(i, i) = adjacency.row(i).sum();
  return L;
}

TEST(ClosedLoop, ConsensusAndPlantEqualMjlsModeMatrices) {
  constexpr unsigned N = 5;
  const double T = 0.1, gap = 10.0;
  ControllerParams params;
  params.kp = 0.7;
  params.kd = 1.3;
  params.topology = Topology::APLF;
  params.stale_policy = StalePolicy::Drop;
  const std::vector<LinkId> links = comm_links(params.topology, N);
  ASSERT_EQ(links.size(), 6u);

  RandomStream rng(2024);
  std::vector<PlantState> states(N);
  for (unsigned i = 0; i < N; ++i)
    states[i] = PlantState{-static_cast<double>(i) * gap + (rng.uniform() - 0.5) * 4.0,
                           rng.uniform() * 2.0 - 1.0, 0.0};
  std::vector<NeighborTable> tables(N, NeighborTable(N));

  auto stack = [&](const std::vector<PlantState>& s) {
    Eigen::VectorXd z(2 * N);
    for (unsigned i = 0; i < N; ++i) {
      z(i) = s[i].x_m + static_cast<double>(i) * gap;  // e = x - r_pos
      z(N + i) = s[i].v_mps;
    }
    return z;
  };

  Eigen::VectorXd z_model = stack(states);
  std::vector<unsigned> modes_seen(64, 0);
  for (std::uint32_t k = 0; k < 300; ++k) {
    const auto mode = static_cast<unsigned>(rng.next_u64() % 64);
    ++modes_seen[mode];
    // Radio: the BSM of step k reaches its receiver iff the link is up.
    for (std::size_t l = 0; l < links.size(); ++l)
      if ((mode >> l) & 1u)
        tables[links[l].receiver].update(BsmInfo{links[l].sender, k, states[links[l].sender].x_m,
                                                 states[links[l].sender].v_mps,
                                                 states[links[l].sender].a_mps2});
    std::vector<double> u(N, 0.0);  // leader: u = 0
    for (unsigned i = 1; i < N; ++i) {
      std::vector<NeighborEstimate> present;
      for (unsigned j = 0; j < N; ++j)
        if (const auto e = tables[i].estimate(j, k, params, T)) present.push_back(*e);
      const RadarMeasurement radar{states[i - 1].x_m - states[i].x_m,
                                   states[i - 1].v_mps - states[i].v_mps};
      u[i] = consensus_command(i, states[i], radar, present, params, gap);
    }
    const Eigen::VectorXd z = stack(states);
    for (unsigned i = 0; i < N; ++i) states[i] = step_plant(states[i], u[i], T);
    const Eigen::MatrixXd A = closed_loop(laplacian(N, links, mode), params.kp, params.kd, T);
    // One step from the true state, and the model propagated on its own.
    const Eigen::VectorXd one_step = A * z;
    z_model = A * z_model;
    const Eigen::VectorXd z_next = stack(states);
    ASSERT_LT((z_next - one_step).cwiseAbs().maxCoeff(), 1e-12) << "step " << k;
    ASSERT_LT((z_next - z_model).cwiseAbs().maxCoeff(), 1e-12) << "step " << k;
  }
  // The test exercised many different modes including the extremes' neighbourhood.
  int distinct = 0;
  for (unsigned c : modes_seen) distinct += c > 0 ? 1 : 0;
  EXPECT_GT(distinct, 50);
  // And the dynamics did something (not a trivial fixed point).
  EXPECT_GT(z_model.head(N).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace platoon::core
