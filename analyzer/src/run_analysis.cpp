#include "platoon/analyzer/run_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <tuple>

#include "platoon/analyzer/case_file.hpp"
#include "platoon/core/scenario.hpp"

namespace platoon::analyzer {

using json = nlohmann::ordered_json;

namespace {

json matrix_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

// Pairs that make a table of `gaps`: on the grid, or every pair.
std::uint64_t table_pairs(const core::IpgCounts& c, core::IpgGaps gaps) {
  return gaps == core::IpgGaps::Overflow ? c.pairs() + c.omitted_pairs() : c.pairs();
}

json counts_json(const core::IpgCounts& c, core::IpgGaps gaps) {
  const bool overflow = gaps == core::IpgGaps::Overflow;
  json j{{"pairs", table_pairs(c, gaps)},
         {"omitted_pairs_over_1000ms", overflow ? 0 : c.omitted_pairs()}};
  if (overflow) {
    j["overflow_pairs"] = c.omitted_pairs();
    j["overflow_gaps"] = c.overflow_gaps();
    j["overflow_mean_gap_steps"] = c.overflow_mean_gap();
  }
  j["rows_without_data"] = c.rows_without_data(gaps);
  if (table_pairs(c, gaps) > 0) {
    j["delivery_ratio"] = c.delivery_ratio(gaps);
    j["tpm"] = matrix_json(c.tpm(gaps));
  }
  return j;
}

}  // namespace

TpmEstimate estimate_tpm(const std::vector<core::LinkRow>& all_rows,
                         const TpmEstimateOptions& options) {
  if (!(options.bin_m > 0.0) || !std::isfinite(options.bin_m))
    throw core::ConfigError("command line", "--bin", "must be a positive number of metres");
  if (!(options.step_ms > 0.0) || !std::isfinite(options.step_ms))
    throw core::ConfigError("command line", "--step-ms", "must be a positive number of ms");
  const int grid = core::ipg_grid_for_step(options.step_ms);
  TpmEstimate out;
  out.step_ms = options.step_ms;
  out.gaps = options.gaps;
  std::vector<const core::LinkRow*> rows;
  for (const core::LinkRow& r : all_rows) {
    out.profile_ids.insert(r.profile_id);
    if (!options.profile_id || r.profile_id == *options.profile_id) rows.push_back(&r);
  }
  std::sort(rows.begin(), rows.end(), [](const core::LinkRow* a, const core::LinkRow* b) {
    return std::tie(a->sender, a->receiver, a->step) < std::tie(b->sender, b->receiver, b->step);
  });
  out.rows_used = rows.size();
  for (std::size_t i = 0; i < rows.size();) {
    LinkGaps link{0, 0, 0, 0, 0, 0.0, core::IpgCounts(grid)};
    link.sender = rows[i]->sender;
    link.receiver = rows[i]->receiver;
    // The deliveries since the last unmodeled row (0: none yet; a gap is >= 1).
    std::uint32_t last_delivery = 0, last_gap = 0;
    bool delivered_before = false;
    double last_delivery_distance = 0.0, distance_sum = 0.0;
    for (; i < rows.size() && rows[i]->sender == link.sender && rows[i]->receiver == link.receiver;
         ++i) {
      const core::LinkRow& r = *rows[i];
      ++link.rows;
      distance_sum += r.distance_m;
      // Unmodeled (or any outcome that is neither delivered nor erased by
      // the channel): the gap around it is unknown.
      if (r.outcome != core::LinkOutcome::Delivered && r.outcome != core::LinkOutcome::Erased) {
        ++link.unmodeled;
        delivered_before = false;
        last_gap = 0;
        continue;
      }
      if (r.outcome != core::LinkOutcome::Delivered) continue;
      ++link.delivered;
      if (delivered_before) {
        const std::uint32_t gap = r.step - last_delivery;
        if (last_gap > 0) {
          link.counts.add_pair(last_gap, gap);
          const double bin =
              std::max(1.0, std::round(last_delivery_distance / options.bin_m)) * options.bin_m;
          out.by_bin.try_emplace(bin, grid).first->second.add_pair(last_gap, gap);
        }
        last_gap = gap;
      }
      delivered_before = true;
      last_delivery = r.step;
      last_delivery_distance = r.distance_m;
    }
    link.mean_distance_m = distance_sum / static_cast<double>(link.rows);
    out.links.push_back(std::move(link));
  }
  return out;
}

core::IpgProfile estimated_profile(const TpmEstimate& estimate, const std::string& name,
                                   const std::string& source) {
  const bool overflow = estimate.gaps == core::IpgGaps::Overflow;
  core::IpgProfile profile;
  profile.name = name;
  profile.step_ms = estimate.step_ms;
  profile.gaps = estimate.gaps;
  std::uint64_t pairs = 0, above_grid = 0;
  std::string filled, unreached;
  for (const auto& [distance, counts] : estimate.by_bin) {
    above_grid += counts.omitted_pairs();
    const std::uint64_t n = table_pairs(counts, estimate.gaps);
    if (n == 0) continue;
    pairs += n;
    core::IpgTable table;
    table.distance_m = distance;
    table.tpm = counts.tpm(estimate.gaps);
    if (overflow) {
      table.overflow_mean_gap = counts.overflow_mean_gap();
      if (counts.overflow_gaps() == 0) {
        table.overflow_mean_gap = counts.grid() + 1.0;
        unreached += fmt::format(" {} m;", distance);
      }
    }
    profile.tables.push_back(table);
    if (const auto empty = counts.rows_without_data(estimate.gaps); !empty.empty())
      filled += fmt::format(" {} m: {};", distance, fmt::join(empty, ","));
  }
  if (profile.tables.empty()) {
    throw core::ConfigError(source, "",
                            overflow ? "no two consecutive inter-packet gaps"
                                     : "no two consecutive inter-packet gaps of 1000 ms or less");
  }
  const std::string grid_ms =
      fmt::format("{:g} ms", core::ipg_grid_for_step(estimate.step_ms) * estimate.step_ms);
  profile.provenance =
      overflow ? fmt::format(
                     "estimated by `analyzer estimate-tpm --gaps overflow` from {}: {} gap pairs, "
                     "{} of them with a gap above {} (the overflow state, each table with the "
                     "mean length of its own; gaps in steps of {:g} ms)",
                     source, pairs, above_grid, grid_ms, estimate.step_ms)
               : fmt::format(
                     "estimated by `analyzer estimate-tpm` from {}: {} gap pairs, {} omitted "
                     "(gap > {}; gaps in steps of {:g} ms)",
                     source, pairs, above_grid, grid_ms, estimate.step_ms);
  if (!filled.empty())
    profile.provenance +=
        "; rows without data, filled with the table's next-gap law (not measured):" + filled;
  if (!unreached.empty())
    profile.provenance +=
        std::string(filled.empty() ? ";" : "") +
        " no gap above the grid counted, the overflow state's mean gap set to its shortest "
        "(not measured):" +
        unreached;
  return profile;
}

json estimate_report(const TpmEstimate& estimate) {
  json links = json::array();
  for (const LinkGaps& l : estimate.links) {
    json j{{"sender", l.sender},       {"receiver", l.receiver},
           {"rows", l.rows},           {"delivered", l.delivered},
           {"unmodeled", l.unmodeled}, {"mean_distance_m", l.mean_distance_m}};
    j.update(counts_json(l.counts, estimate.gaps));
    links.push_back(j);
  }
  json bins = json::array();
  for (const auto& [distance, counts] : estimate.by_bin) {
    json j{{"distance_m", distance}};
    j.update(counts_json(counts, estimate.gaps));
    bins.push_back(j);
  }
  return json{{"rows_used", estimate.rows_used},
              {"profile_ids", estimate.profile_ids},
              {"gaps", core::to_string(estimate.gaps)},
              {"links", links},
              {"pooled_by_distance", bins}};
}

json run_metrics(const std::filesystem::path& run_dir, const MetricsOptions& options) {
  const auto summary_file = run_dir / "summary.json";
  json summary;
  if (std::ifstream in(summary_file); in) {
    summary = json::parse(in, nullptr, false);
    if (summary.is_discarded()) throw core::ConfigError(summary_file.string(), "", "invalid JSON");
  }
  const std::vector<core::StateRow> states = core::read_states_csv(run_dir / "states.csv");
  if (states.empty()) throw core::ConfigError((run_dir / "states.csv").string(), "", "no rows");
  unsigned vehicles = 0;
  for (const core::StateRow& r : states) vehicles = std::max(vehicles, r.vehicle + 1);
  double gap = 0.0;
  if (options.desired_gap_m) {
    gap = *options.desired_gap_m;
  } else if (summary.contains("desired_gap_m") && summary["desired_gap_m"].is_number()) {
    gap = summary["desired_gap_m"].get<double>();
  } else {
    throw core::ConfigError(summary_file.string(), "desired_gap_m",
                            "missing (an older run, or no summary): give --gap");
  }
  if (!(gap > 0.0) || !std::isfinite(gap))
    throw core::ConfigError(summary_file.string(), "desired_gap_m", "must be a positive number");
  const core::PlatoonMetrics m = core::compute_metrics(states, vehicles, gap);
  json out{{"run", run_dir.string()},
           {"vehicles", vehicles},
           {"desired_gap_m", gap},
           {"mean_abs_spacing_error_m", m.mean_abs_spacing_error_m},
           {"max_abs_spacing_error_m", m.max_abs_spacing_error_m},
           {"mean_speed_diff_mps", m.mean_speed_diff_mps},
           {"mean_accel_diff_mps2", m.mean_accel_diff_mps2}};
  if (std::filesystem::exists(run_dir / "links.csv")) {
    const TpmEstimate e = estimate_tpm(core::read_links_csv(run_dir / "links.csv"), {});
    json links = json::array();
    for (const LinkGaps& l : e.links) {
      links.push_back(
          {{"sender", l.sender},
           {"receiver", l.receiver},
           {"delivery_ratio",
            l.rows > 0 ? static_cast<double>(l.delivered) / static_cast<double>(l.rows) : 0.0},
           {"unmodeled", l.unmodeled},
           {"mean_distance_m", l.mean_distance_m}});
    }
    out["links"] = links;
  }
  return out;
}

}  // namespace platoon::analyzer
