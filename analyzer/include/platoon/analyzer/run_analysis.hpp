#pragma once
// Analysis of the files a run leaves (links.csv, states.csv, summary.json):
// `analyzer estimate-tpm` and `analyzer metrics`. Uses platoon::core's
// readers, so it lives in the platoon_analyzer_runs library.
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "platoon/core/ipg_estimation.hpp"
#include "platoon/core/records.hpp"

namespace platoon::analyzer {

struct TpmEstimateOptions {
  std::optional<std::uint32_t> profile_id;  // only rows recorded under this profile
  double bin_m = 25.0;                      // distance bins of the pooled tables
  double step_ms = 100.0;                   // the run's step: the grid is 1000 ms of them
  // Truncated: gaps above the grid omitted (the paper's tables). Overflow:
  // one more state for them, with their mean length (what the emulator's
  // overflow profiles are).
  core::IpgGaps gaps = core::IpgGaps::Truncated;
};

// One directed link's gaps. A gap is the number of steps between two
// deliveries; an unmodeled row breaks the sequence (the gap around it is
// unknown, so it is not counted rather than guessed).
struct LinkGaps {
  unsigned sender = 0, receiver = 0;
  std::uint64_t rows = 0, delivered = 0, unmodeled = 0;
  double mean_distance_m = 0.0;
  core::IpgCounts counts;  // on the grid of TpmEstimateOptions::step_ms
};

struct TpmEstimate {
  std::vector<LinkGaps> links;               // by (sender, receiver)
  std::map<double, core::IpgCounts> by_bin;  // pooled: pair binned at the distance the
                                             // next gap was drawn at (its first delivery)
  std::set<std::uint32_t> profile_ids;       // seen in the rows (before filtering)
  std::uint64_t rows_used = 0;
  double step_ms = 100.0;
  core::IpgGaps gaps = core::IpgGaps::Truncated;  // of the tables made from the counts
};

TpmEstimate estimate_tpm(const std::vector<core::LinkRow>& rows, const TpmEstimateOptions& options);

// Pooled tables as a loss profile the emulator loads; bins without any pair
// are left out (not invented), rows without data are filled as
// core::IpgCounts::tpm() says and named in the provenance. Overflow tables
// take the mean length of the gaps above the grid that the bin counted; a
// bin that counted none gets the shortest such gap (grid + 1 steps, the
// loader's minimum, for a state the chain then reaches only through filled
// rows), and the provenance says so.
core::IpgProfile estimated_profile(const TpmEstimate& estimate, const std::string& name,
                                   const std::string& source);

// JSON: per link and per bin, pairs, omitted pairs, rows without data,
// delivery ratio, TPM (with the overflow state and the mean length of its
// gaps when the estimate's tables have one).
nlohmann::ordered_json estimate_report(const TpmEstimate& estimate);

// `analyzer metrics DIR`: the paper's Section V metrics from DIR/states.csv,
// with the vehicle count and desired gap from DIR/summary.json unless given,
// and per-link delivery ratios from DIR/links.csv when it exists.
struct MetricsOptions {
  std::optional<double> desired_gap_m;
};
nlohmann::ordered_json run_metrics(const std::filesystem::path& run_dir,
                                   const MetricsOptions& options = {});

}  // namespace platoon::analyzer
