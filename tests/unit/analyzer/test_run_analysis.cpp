// `analyzer estimate-tpm`, `analyzer metrics` and `analyzer validate`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "platoon/analyzer/case_file.hpp"
#include "platoon/analyzer/emulator_validation.hpp"
#include "platoon/analyzer/run_analysis.hpp"
#include "platoon/core/link_model.hpp"
#include "platoon/core/rng.hpp"
#include "platoon/core/scenario.hpp"

namespace platoon::analyzer {
namespace {

namespace fs = std::filesystem;
const fs::path kData = fs::path(PLATOON_SOURCE_DIR) / "tests/unit/analyzer/data";

// A bursty 10x10 IPG chain (every row different, every entry > 0).
Eigen::MatrixXd known_tpm() {
  Eigen::MatrixXd p(core::kIpgStates, core::kIpgStates);
  for (int g = 0; g < core::kIpgStates; ++g)
    for (int h = 0; h < core::kIpgStates; ++h)
      p(g, h) = std::exp(-0.6 * h) * (1.0 + (g == h ? 3.0 : 0.0)) + 0.01 * (g + 1);
  for (int g = 0; g < core::kIpgStates; ++g) p.row(g) /= p.row(g).sum();
  return p;
}

// links.csv rows of one link whose gaps follow `p`: erased between deliveries.
std::vector<core::LinkRow> rows_from_gaps(const Eigen::MatrixXd& p, std::size_t gaps,
                                          std::uint64_t seed, double distance_m) {
  std::mt19937_64 rng(seed);
  std::vector<core::LinkRow> rows;
  int g = 0;
  std::uint32_t step = 0;
  for (std::size_t m = 0; m < gaps; ++m) {
    const Eigen::RowVectorXd row = p.row(g);  // contiguous (p is column-major)
    std::discrete_distribution<int> next(row.data(), row.data() + row.size());
    g = next(rng);
    for (int e = 0; e < g; ++e)
      rows.push_back(
          {step++, 0, 2, 0, core::LinkOutcome::Erased, core::LossReason::IpgGap, 0, distance_m});
    rows.push_back(
        {step++, 0, 2, 0, core::LinkOutcome::Delivered, core::LossReason::None, 0, distance_m});
  }
  return rows;
}

TEST(EstimateTpm, RecoversAKnownTpmFromSimulatedGaps) {
  const Eigen::MatrixXd p = known_tpm();
  const TpmEstimate e = estimate_tpm(rows_from_gaps(p, 200000, 7, 50.0), {});
  ASSERT_EQ(e.links.size(), 1u);
  const core::IpgCounts& c = e.links[0].counts;
  EXPECT_EQ(c.pairs() + 1, e.links[0].delivered - 1);  // first delivery starts, second is a gap
  EXPECT_TRUE(c.rows_without_data().empty());
  const Eigen::MatrixXd est = c.tpm();
  for (int g = 0; g < core::kIpgStates; ++g) {
    double row_n = 0;
    for (int h = 0; h < core::kIpgStates; ++h) row_n += static_cast<double>(c.count(g + 1, h + 1));
    for (int h = 0; h < core::kIpgStates; ++h) {
      // 5 binomial standard deviations: a real bias of the estimator shows.
      const double sd = std::sqrt(p(g, h) * (1 - p(g, h)) / row_n);
      EXPECT_NEAR(est(g, h), p(g, h), 5 * sd) << "row " << g + 1 << " col " << h + 1;
    }
  }
  // Pooled by distance: everything at 50 m.
  ASSERT_EQ(e.by_bin.size(), 1u);
  EXPECT_EQ(e.by_bin.begin()->first, 50.0);
  EXPECT_EQ(e.by_bin.begin()->second.pairs(), c.pairs());
}

TEST(EstimateTpm, UnmodeledRowsBreakTheSequenceAndLongGapsAreOmitted) {
  using O = core::LinkOutcome;
  std::vector<core::LinkRow> rows;
  const auto row = [&](std::uint32_t step, O o) {
    rows.push_back({step, 1, 3, step, o, core::LossReason::None, 0, 100.0});
  };
  // Deliveries at 0, 1, 3 (gaps 1, 2: one pair), unmodeled at 4, deliveries
  // at 5, 6, 7 (gaps 1, 1: one pair; nothing across the unmodeled row), then
  // 19 (gap 12 > 10: the pair (1, 12) is omitted).
  for (std::uint32_t k = 0; k <= 19; ++k) {
    const bool delivered = k == 0 || k == 1 || k == 3 || k == 5 || k == 6 || k == 7 || k == 19;
    row(k, k == 4 ? O::Unmodeled : delivered ? O::Delivered : O::Erased);
  }
  const TpmEstimate e = estimate_tpm(rows, {});
  const core::IpgCounts& c = e.links.at(0).counts;
  EXPECT_EQ(c.pairs(), 2u);
  EXPECT_EQ(c.count(1, 2), 1u);
  EXPECT_EQ(c.count(1, 1), 1u);
  EXPECT_EQ(c.omitted_pairs(), 1u);
  EXPECT_EQ(e.links[0].unmodeled, 1u);
  // Rows 2..10 never observed: flagged, and filled with the next-gap law.
  EXPECT_EQ(c.rows_without_data(), (std::vector<int>{2, 3, 4, 5, 6, 7, 8, 9, 10}));
  const Eigen::MatrixXd p = c.tpm();
  EXPECT_DOUBLE_EQ(p(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(p(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(p(5, 0), 0.5);
}

TEST(EstimateTpm, EstimatedProfileLoadsBackIntoTheEmulatorFormat) {
  const Eigen::MatrixXd p = known_tpm();
  std::vector<core::LinkRow> rows = rows_from_gaps(p, 20000, 1, 50.0);
  std::vector<core::LinkRow> far = rows_from_gaps(p, 20000, 2, 148.0);  // bins to 150 m
  for (auto& r : far) r.receiver = 4;
  rows.insert(rows.end(), far.begin(), far.end());
  const TpmEstimate e = estimate_tpm(rows, {});
  ASSERT_EQ(e.by_bin.size(), 2u);
  const core::IpgProfile profile = estimated_profile(e, "est", "links.csv");
  const fs::path file = fs::temp_directory_path() / "estimated-profile.textproto";
  std::ofstream(file) << core::loss_profile_text(profile);
  const core::IpgProfile loaded = core::load_profile(file);
  ASSERT_EQ(loaded.tables.size(), 2u);
  EXPECT_EQ(loaded.tables[0].distance_m, 50.0);
  EXPECT_EQ(loaded.tables[1].distance_m, 150.0);
  EXPECT_LT((loaded.tables[0].tpm - e.by_bin.at(50.0).tpm()).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_NE(loaded.provenance.find("estimated by `analyzer estimate-tpm` from links.csv"),
            std::string::npos);
  fs::remove(file);
}

TEST(EstimateTpm, OverflowTablesKeepTheLongGapsAsAStateWithTheirMeanLength) {
  using O = core::LinkOutcome;
  std::vector<core::LinkRow> rows;
  // Deliveries at 0, 1, 13, 15, 30, 31: gaps 1, 12, 2, 15, 1.
  for (std::uint32_t k = 0; k <= 31; ++k) {
    const bool delivered = k == 0 || k == 1 || k == 13 || k == 15 || k == 30 || k == 31;
    rows.push_back(
        {k, 1, 3, k, delivered ? O::Delivered : O::Erased, core::LossReason::None, 0, 100.0});
  }
  // Truncated, as in the paper: every pair has a gap above 10 steps.
  const TpmEstimate truncated = estimate_tpm(rows, {});
  EXPECT_EQ(truncated.links.at(0).counts.pairs(), 0u);
  EXPECT_EQ(truncated.links[0].counts.omitted_pairs(), 4u);
  EXPECT_THROW(estimated_profile(truncated, "x", "links.csv"), core::ConfigError);

  TpmEstimateOptions options;
  options.gaps = core::IpgGaps::Overflow;
  const TpmEstimate e = estimate_tpm(rows, options);
  const core::IpgCounts& c = e.links.at(0).counts;
  EXPECT_EQ(c.overflow_gaps(), 2u);               // 12 and 15 follow a counted gap
  EXPECT_DOUBLE_EQ(c.overflow_mean_gap(), 13.5);  // their mean length
  EXPECT_DOUBLE_EQ(c.delivery_ratio(core::IpgGaps::Overflow), 4.0 / 30.0);  // 12, 2, 15, 1
  const Eigen::MatrixXd p = c.tpm(core::IpgGaps::Overflow);
  ASSERT_EQ(p.rows(), 11);
  EXPECT_DOUBLE_EQ(p(0, 10), 1.0);  // 1 -> 12
  EXPECT_DOUBLE_EQ(p(1, 10), 1.0);  // 2 -> 15
  EXPECT_DOUBLE_EQ(p(10, 1), 0.5);  // 12 -> 2
  EXPECT_DOUBLE_EQ(p(10, 0), 0.5);  // 15 -> 1
  const nlohmann::ordered_json link = estimate_report(e)["links"][0];
  EXPECT_EQ(link["pairs"], 4);
  EXPECT_EQ(link["omitted_pairs_over_1000ms"], 0);
  EXPECT_EQ(link["overflow_mean_gap_steps"], 13.5);
  EXPECT_EQ(link["tpm"].size(), 11u);
  EXPECT_EQ(estimate_report(e)["gaps"], "overflow");

  const core::IpgProfile profile = estimated_profile(e, "est", "links.csv");
  EXPECT_EQ(profile.gaps, core::IpgGaps::Overflow);
  ASSERT_EQ(profile.tables.size(), 1u);
  EXPECT_EQ(profile.tables[0].overflow_mean_gap, 13.5);
  EXPECT_NE(profile.provenance.find("4 gap pairs, 4 of them with a gap above 1000 ms"),
            std::string::npos)
      << profile.provenance;
}

TEST(EstimateTpm, AnOverflowBinWithoutALongGapGetsTheShortestAndSaysSo) {
  const Eigen::MatrixXd p = known_tpm();  // gaps of 1..10 steps only
  TpmEstimateOptions options;
  options.gaps = core::IpgGaps::Overflow;
  const TpmEstimate e = estimate_tpm(rows_from_gaps(p, 2000, 3, 50.0), options);
  const core::IpgProfile profile = estimated_profile(e, "est", "links.csv");
  ASSERT_EQ(profile.tables.size(), 1u);
  EXPECT_EQ(profile.tables[0].overflow_mean_gap, 11.0);  // the loader's minimum, not a guess
  EXPECT_NE(profile.provenance.find("no gap above the grid counted"), std::string::npos);
  EXPECT_NE(profile.provenance.find("rows without data"), std::string::npos)
      << "the overflow state's own row";
  EXPECT_EQ(profile.provenance.find(";;"), std::string::npos) << profile.provenance;
  // A state the data never reached still makes a profile the emulator loads.
  const fs::path file = fs::temp_directory_path() / "estimated-unreached-overflow.textproto";
  std::ofstream(file) << core::loss_profile_text(profile);
  const core::IpgProfile loaded = core::load_profile(file);
  fs::remove(file);
  EXPECT_EQ(loaded.gaps, core::IpgGaps::Overflow);
  EXPECT_EQ(loaded.tables.at(0).overflow_mean_gap, 11.0);
  EXPECT_NEAR(loaded.tables[0].stationary(10), 0.0, 1e-12) << "the overflow state is never visited";
}

// The round trip a user makes: the emulator's link model driven by a shipped
// overflow profile, its links.csv rows estimated back with --gaps overflow.
// The TPM, the overflow state's mean gap and the delivery ratio come back
// within their sampling error, and the written profile loads as an overflow
// profile with them.
TEST(EstimateTpm, RecoversAShippedOverflowProfileFromTheEmulatorsLinkModel) {
  const core::IpgProfile shipped =
      core::load_profile(PLATOON_SOURCE_DIR "/profiles/overflow/high-cc.textproto");
  constexpr double kDistance = 500.0;
  const core::IpgTable& table = shipped.nearest(kDistance);
  ASSERT_TRUE(table.overflow());
  core::IpgMarkovLink link(shipped, core::RandomStream(20261225));
  std::vector<core::LinkRow> rows;
  constexpr std::uint32_t kSteps = 3'000'000;
  rows.reserve(kSteps);
  for (std::uint32_t k = 0; k < kSteps; ++k) {
    const bool delivered = link.step(k, kDistance).delivered;
    rows.push_back({k, 0, 1, k,
                    delivered ? core::LinkOutcome::Delivered : core::LinkOutcome::Erased,
                    delivered ? core::LossReason::None : core::LossReason::IpgGap, 0, kDistance});
  }
  TpmEstimateOptions options;
  options.gaps = core::IpgGaps::Overflow;
  options.bin_m = 100.0;
  const TpmEstimate e = estimate_tpm(rows, options);
  const core::IpgCounts& c = e.by_bin.at(kDistance);
  const int states = table.states();
  const Eigen::MatrixXd est = c.tpm(core::IpgGaps::Overflow);
  ASSERT_EQ(est.rows(), states);
  int rows_checked = 0;
  for (int g = 0; g < states; ++g) {
    double row_n = 0;
    for (int h = 0; h < states; ++h) row_n += static_cast<double>(c.count(g + 1, h + 1));
    if (row_n < 200) continue;  // a row the chain seldom visits says little
    ++rows_checked;
    for (int h = 0; h < states; ++h) {
      const double sd = std::sqrt(table.tpm(g, h) * (1 - table.tpm(g, h)) / row_n);
      EXPECT_NEAR(est(g, h), table.tpm(g, h), 5 * sd + 1e-12)
          << "row " << g + 1 << " col " << h + 1;
    }
  }
  EXPECT_GE(rows_checked, states / 2) << "the test must cover most of the TPM";
  // Overflow gaps: grid + 1 + a geometric number of steps, q = 1 / (mean - grid).
  ASSERT_GT(c.overflow_gaps(), 1000u);
  const double q = 1.0 / (table.overflow_mean_gap - table.grid());
  EXPECT_NEAR(c.overflow_mean_gap(), table.overflow_mean_gap,
              5.0 * std::sqrt((1.0 - q) / (q * q) / static_cast<double>(c.overflow_gaps())));
  EXPECT_NEAR(c.delivery_ratio(core::IpgGaps::Overflow), table.delivery_ratio(),
              0.02 * table.delivery_ratio());

  const core::IpgProfile profile = estimated_profile(e, "est", "links.csv");
  const fs::path file = fs::temp_directory_path() / "estimated-overflow-profile.textproto";
  std::ofstream(file) << core::loss_profile_text(profile);
  const core::IpgProfile loaded = core::load_profile(file);
  fs::remove(file);
  EXPECT_EQ(loaded.gaps, core::IpgGaps::Overflow);
  ASSERT_EQ(loaded.tables.size(), 1u);
  EXPECT_NEAR(loaded.tables[0].overflow_mean_gap, c.overflow_mean_gap(), 1e-9);
  EXPECT_NEAR(loaded.tables[0].delivery_ratio(), table.delivery_ratio(),
              0.02 * table.delivery_ratio());
}

TEST(EstimateTpm, NoPairAtAllIsAnErrorNotAnInventedTable) {
  std::vector<core::LinkRow> rows = {
      {0, 0, 2, 0, core::LinkOutcome::Delivered, core::LossReason::None, 0, 50.0}};
  const TpmEstimate e = estimate_tpm(rows, {});
  EXPECT_THROW(estimated_profile(e, "x", "links.csv"), core::ConfigError);
  EXPECT_FALSE(estimate_report(e)["links"][0].contains("tpm"));
}

TEST(RunMetrics, ReadsTheRunDirectoryAndNamesAMissingField) {
  const fs::path dir = fs::temp_directory_path() / "analyzer-metrics-run";
  fs::create_directories(dir);
  std::vector<core::StateRow> states;
  for (std::uint32_t k = 0; k < 10; ++k)
    for (unsigned i = 0; i < 3; ++i)
      states.push_back({k, i, 100.0 - i * 20.0 + (i == 2 ? 0.5 : 0.0), 20.0 + 0.1 * i, 0.0, 0.0});
  core::write_states_csv(dir / "states.csv", states);
  std::ofstream(dir / "summary.json") << R"({"vehicles": 3})";
  try {
    run_metrics(dir);
    FAIL() << "no desired gap: must be refused";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.field(), "desired_gap_m");
    EXPECT_NE(e.file().find("summary.json"), std::string::npos);
  }
  std::ofstream(dir / "summary.json") << R"({"vehicles": 3, "desired_gap_m": 20})";
  const auto m = run_metrics(dir);
  const core::PlatoonMetrics ref =
      core::compute_metrics(core::read_states_csv(dir / "states.csv"), 3, 20.0);
  EXPECT_EQ(m["vehicles"], 3);
  EXPECT_DOUBLE_EQ(m["mean_abs_spacing_error_m"].get<double>(), ref.mean_abs_spacing_error_m);
  EXPECT_DOUBLE_EQ(m["mean_speed_diff_mps"].get<double>(), ref.mean_speed_diff_mps);
  EXPECT_GT(ref.mean_abs_spacing_error_m, 0.0);
  fs::remove_all(dir);
}

TEST(Validation, EmulatorRunsDecayAtTheAnalyzersRate) {
  ValidationOptions o;
  o.runs = 1000;
  const DecayValidation v = validate_decay_rate(kData / "validation3.textproto", o);
  // The exact curve's far rate is rho(S) from the eigensolver ...
  EXPECT_NEAR(v.rho_far_exact, v.rho_s, 1e-6);
  // ... and the runs follow the exact curve within their Monte Carlo error,
  EXPECT_LE(std::abs(v.rho_hat - v.rho_window_exact), 3 * v.standard_error) << v.report().dump(2);
  EXPECT_TRUE(v.agrees());
  // which is small enough to tell rho(S) from the radar-only floor 0.92^2.
  EXPECT_LT(30 * v.standard_error, v.rho_s - 0.8464);
  // Pointwise, the mean square error of the runs tracks the exact one.
  for (std::uint32_t k = 0; k < v.fit_to; k += (k < 8 ? 1 : 25)) {
    EXPECT_NEAR(v.mean_square_error[k] / v.exact_square_error[k], 1.0, 0.05) << "step " << k;
  }
}

TEST(Validation, RefusesScenariosWhoseEmulationIsNotTheMjls) {
  const fs::path file = fs::temp_directory_path() / "validation-extrapolate.textproto";
  std::ostringstream contents;
  contents << std::ifstream(kData / "validation3.textproto").rdbuf();
  std::string text = contents.str();
  text.replace(text.find("STALE_DROP"), 10, "STALE_EXTRAPOLATE");
  std::ofstream(file) << text;
  try {
    validate_decay_rate(file, {});
    FAIL() << "extrapolation is not the MJLS: must be refused";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.field(), "controller.stale_policy");
  }
  fs::remove(file);
}

}  // namespace
}  // namespace platoon::analyzer
