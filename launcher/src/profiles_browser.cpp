#include "platoon/launcher/profiles_browser.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "platoon/core/scenario.hpp"

namespace platoon::launcher {
namespace {

// Deliveries per step implied by a table: 1 / E_mu[gap].
double delivery_ratio(const core::IpgTable& table) {
  return table.delivery_ratio();
}

// "300" for a gap of 3 steps of 100 ms, ">1000" for the overflow state.
std::string gap_label(const core::IpgTable& table, int state, double step_ms) {
  if (table.overflow() && state == table.grid())
    return fmt::format(">{:g}", table.grid() * step_ms);
  return fmt::format("{:g}", (state + 1) * step_ms);
}

std::string format_table(const core::IpgTable& table, double step_ms) {
  std::string out = fmt::format("  distance {} m: delivery ratio {:.4f} per step", table.distance_m,
                                delivery_ratio(table));
  if (table.simulated_pdr >= 0.0) out += fmt::format(" (simulated {:.4f})", table.simulated_pdr);
  out += "\n";
  // The overflow state's row says how often a gap leaves the grid, not how
  // long it lasts: that is its mean length.
  if (table.overflow()) {
    out += fmt::format("    overflow state: mean gap {:g} steps ({:g} ms)\n",
                       table.overflow_mean_gap, table.overflow_mean_gap * step_ms);
  }
  out += "    stationary";
  for (int g = 0; g < table.states(); ++g) out += fmt::format(" {:6.4f}", table.stationary(g));
  out += "\n    g\\g'      ";
  for (int g = 0; g < table.states(); ++g)
    out += fmt::format(" {:>6}", gap_label(table, g, step_ms));
  out += "\n";
  for (int r = 0; r < table.states(); ++r) {
    out += fmt::format("    {:>5} ms  ", gap_label(table, r, step_ms));
    for (int c = 0; c < table.states(); ++c) out += fmt::format(" {:6.4f}", table.tpm(r, c));
    out += "\n";
  }
  return out;
}

}  // namespace

std::string list_profiles(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".textproto") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::string out = fmt::format("{:<22} {:<8} {:<4} {:<22} {:>9} {:>9}\n", "file", "density", "CC",
                                "distances", "pdr@25m", "pdr@175m");
  for (const auto& file : files) {
    const core::IpgProfile p = core::load_profile(file);
    out += fmt::format("{:<22} {:<8} {:<4} {:<22} {:>9.4f} {:>9.4f}\n", file.filename().string(),
                       core::to_string(p.density), p.congestion_control ? "yes" : "no",
                       fmt::format("{}..{} m ({})", p.tables.front().distance_m,
                                   p.tables.back().distance_m, p.tables.size()),
                       delivery_ratio(p.nearest(25.0)), delivery_ratio(p.nearest(175.0)));
  }
  return out;
}

std::string show_profile(const std::filesystem::path& file, std::optional<double> distance_m) {
  const core::IpgProfile p = core::load_profile(file);
  std::string out =
      fmt::format("{} ({} density, CC {}, gaps in steps of {:g} ms, {} tables)\n{}\n", p.name,
                  core::to_string(p.density), p.congestion_control ? "on" : "off", p.step_ms,
                  core::to_string(p.gaps), p.provenance);
  if (distance_m) return out + format_table(p.nearest(*distance_m), p.step_ms);
  for (const core::IpgTable& table : p.tables) out += format_table(table, p.step_ms);
  return out;
}

}  // namespace platoon::launcher
