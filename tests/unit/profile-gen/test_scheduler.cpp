// Sensing-based SPS (TS 36.213 s14.1.1.6, TS 36.321 s5.14.1.1): the selection
// never picks a resource excluded by sensing, the threshold is raised exactly
// as far as needed, the pick is among the 20 % lowest S-RSSI, and the
// reselection counter follows its law; in a real simulation as well.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

#include "../../support/chi_square.hpp"
#include "helpers.hpp"
#include "platoon/core/rng.hpp"
#include "platoon/sidelink/scheduler.hpp"
#include "platoon/sidelink/simulator.hpp"

namespace platoon::sidelink {
namespace {

// An independent statement of step 1: excluded at threshold th?
bool excluded_at(const SelectionInput& in, int candidate, double th) {
  const int w = candidate / in.subchannels, s = candidate % in.subchannels;
  if (in.unmonitored[static_cast<std::size_t>(w)]) return true;
  for (const SensedReservation& r : in.reservations)
    if (r.subframe == w && r.subchannel == s && r.power_dbm > th) return true;
  return false;
}

int left_at(const SelectionInput& in, double th) {
  int left = 0;
  for (int c = 0; c < in.window * in.subchannels; ++c) left += excluded_at(in, c, th) ? 0 : 1;
  return left;
}

// Checks one selection against the rules, recomputed from its input alone.
void expect_follows_the_rules(const SelectionInput& in, const Selection& out) {
  const int total = in.window * in.subchannels;
  const int needed = static_cast<int>(std::ceil(in.min_fraction * total - 1e-9));
  const int chosen = out.subframe * in.subchannels + out.subchannel;
  ASSERT_GE(chosen, 0);
  ASSERT_LT(chosen, total);
  // The final threshold: the first of th0, th0 + 3, ... leaving enough (or
  // above every sensed power).
  double strongest = -1e300;
  for (const auto& r : in.reservations) strongest = std::max(strongest, r.power_dbm);
  double th = in.threshold_dbm;
  while (left_at(in, th) < needed && th < strongest) th += in.threshold_step_db;
  EXPECT_DOUBLE_EQ(out.threshold_dbm, th);
  EXPECT_FALSE(excluded_at(in, chosen, th)) << "picked an excluded resource";
  EXPECT_FALSE(out.excluded[static_cast<std::size_t>(chosen)]);
  for (int c = 0; c < total; ++c)
    EXPECT_EQ(out.excluded[static_cast<std::size_t>(c)], excluded_at(in, c, th)) << c;
  // Among the `needed` lowest S-RSSI of those left: fewer than `needed`
  // remaining candidates are strictly quieter than the chosen one.
  int quieter = 0;
  for (int c = 0; c < total; ++c)
    if (!excluded_at(in, c, th) &&
        in.rssi_mw[static_cast<std::size_t>(c)] < in.rssi_mw[static_cast<std::size_t>(chosen)])
      ++quieter;
  EXPECT_LT(quieter, needed);
  EXPECT_TRUE(std::binary_search(out.best.begin(), out.best.end(), chosen));
  EXPECT_EQ(static_cast<int>(out.best.size()), std::min(needed, std::max(1, left_at(in, th))));
}

SelectionInput random_input(core::RandomStream& rng, int reservations) {
  SelectionInput in;
  in.unmonitored.assign(100, false);
  for (int k = 0; k < 2; ++k) in.unmonitored[uniform_index(rng, 100)] = true;
  for (int k = 0; k < reservations; ++k)
    in.reservations.push_back({static_cast<int>(uniform_index(rng, 100)),
                               static_cast<int>(uniform_index(rng, 4)),
                               -100.0 + 60.0 * rng.uniform()});
  in.rssi_mw.resize(400);
  for (double& r : in.rssi_mw) r = rng.uniform() < 0.3 ? 0.0 : 1e-9 * rng.uniform();
  return in;
}

TEST(Selection, NeverPicksAnExcludedResourceAndRaisesTheThresholdOnlyAsNeeded) {
  core::RandomStream rng(11);
  // From an idle channel to one where every candidate is reserved several times.
  for (const int reservations : {0, 50, 200, 320, 390, 1000}) {
    for (int trial = 0; trial < 200; ++trial) {
      const SelectionInput in = random_input(rng, reservations);
      const Selection out = select_resource(in, rng);
      expect_follows_the_rules(in, out);
      if (HasFatalFailure() || HasFailure()) return;
    }
  }
}

TEST(Selection, OnAFullChannelLeavesOnlyTheWeakestReservationsAvailable) {
  // Every candidate reserved: 80 at -95 dBm, the rest at -60 dBm. Raising
  // -89.2 dBm by 3 dB never frees the -60 dBm ones before the -95 dBm ones.
  SelectionInput in;
  in.unmonitored.assign(100, false);
  in.rssi_mw.assign(400, 1e-9);
  std::set<int> weak;
  core::RandomStream rng(3);
  for (int c = 0; c < 400; ++c) {
    const bool is_weak = c % 5 == 0;
    if (is_weak) weak.insert(c);
    in.reservations.push_back({c / 4, c % 4, is_weak ? -95.0 : -60.0});
  }
  in.threshold_dbm = -100.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Selection out = select_resource(in, rng);
    EXPECT_EQ(out.threshold_dbm, -94.0) << "-100 + 2 x 3 dB frees the -95 dBm ones";
    EXPECT_TRUE(weak.count(out.subframe * 4 + out.subchannel));
  }
}

// Chi-square of the counts of 5..15 against the uniform law.
platoon::test::ChiSquare uniform_fit(const std::array<double, 11>& counts) {
  return platoon::test::chi_square_rows({std::vector<double>(counts.begin(), counts.end())},
                                        {std::vector<double>(11, 1.0 / 11.0)});
}

TEST(ReselectionCounter, IsUniformOnFiveToFifteen) {
  core::RandomStream rng(5);
  std::array<double, 11> counts{};
  for (int k = 0; k < 110000; ++k) {
    const int c = draw_reselection_counter(rng);
    ASSERT_GE(c, kCounterMin);
    ASSERT_LE(c, kCounterMax);
    ++counts[static_cast<std::size_t>(c - kCounterMin)];
  }
  EXPECT_GT(uniform_fit(counts).p_value, 1e-3);
}

// Records what a simulation did, to check it against the rules afterwards.
class Recorder : public Observer {
 public:
  struct Tx {
    std::uint32_t vehicle;
    std::int64_t subframe;
    int subchannel;
  };
  void on_selection(std::uint32_t v, std::int64_t n, const SelectionInput& in,
                    const Selection& out) override {
    ++selections;
    expect_follows_the_rules(in, out);
    // Every sensed reservation is the next occurrence of a real transmission
    // one period before, in the same subchannel.
    for (const SensedReservation& r : in.reservations) {
      const std::int64_t sent = n + 1 + r.subframe - 100;
      ++reservations_seen;
      if (!transmitted.count({sent, r.subchannel}))
        ADD_FAILURE() << "vehicle " << v << " at " << n << " sensed a reservation nobody made";
    }
  }
  void on_counter(std::uint32_t, int counter) override { counters.push_back(counter); }
  void on_transmission(std::uint32_t v, std::int64_t t, int s) override {
    transmitted.insert({t, s});
    txs.push_back({v, t, s});
  }
  std::set<std::pair<std::int64_t, int>> transmitted;
  std::vector<Tx> txs;
  std::vector<int> counters;
  std::size_t selections = 0, reservations_seen = 0;
};

TEST(SimulatedScheduling, FollowsTheRulesAndTheCounterLaw) {
  const Parameters p = test::short_run(0.2, 3);
  Recorder recorder;
  SimulationOptions o;
  o.bin_centres_m = {100};
  o.observer = &recorder;
  (void)simulate(p, o);
  EXPECT_GT(recorder.selections, 1000u);
  EXPECT_GT(recorder.reservations_seen, 50000u);
  // Counters: every draw uniform on 5..15 (chi-square, 11 cells).
  std::array<double, 11> counts{};
  for (const int c : recorder.counters) {
    ASSERT_GE(c, kCounterMin);
    ASSERT_LE(c, kCounterMax);
    ++counts[static_cast<std::size_t>(c - kCounterMin)];
  }
  EXPECT_GT(uniform_fit(counts).p_value, 1e-3);
  // With keep probability 0 a reservation serves exactly its counter's
  // number of transmissions: between two reselections of a vehicle there
  // are 5..15 of its transmissions (the first and last reservation cut off).
  std::map<std::uint32_t, std::vector<std::pair<std::int64_t, int>>> by_vehicle;
  for (const auto& tx : recorder.txs)
    by_vehicle[tx.vehicle].push_back({tx.subframe, tx.subchannel});
  ASSERT_EQ(p.keep_probability, 0.0);
  std::size_t runs = 0;
  for (const auto& [v, seq] : by_vehicle) {
    std::vector<int> lengths{1};
    for (std::size_t k = 1; k < seq.size(); ++k) {
      const bool same =
          seq[k].first - seq[k - 1].first == 100 && seq[k].second == seq[k - 1].second;
      if (same)
        ++lengths.back();
      else
        lengths.push_back(1);
    }
    // Inner runs only. A reselection never keeps the subframe (the vehicle
    // did not monitor it: TS 36.213 step 5), so runs do not merge.
    for (std::size_t k = 1; k + 1 < lengths.size(); ++k) {
      EXPECT_GE(lengths[k], kCounterMin) << v;
      EXPECT_LE(lengths[k], kCounterMax) << v;
      ++runs;
    }
  }
  EXPECT_GT(runs, 500u);
}

}  // namespace
}  // namespace platoon::sidelink
