// derive-profiles: writes the default IPG loss profiles (profiles/*.textproto),
// derived from published PDR figures; see profiles/README.md.
#include "derivation.hpp"
#include "profile_files.hpp"

// GCC 12 reports a false -Wnull-dereference inside CLI11's inlined string
// splitting (CLI/StringTools.hpp) at -O2; it is not in this file's code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop
#include <fmt/format.h>

#include <exception>
#include <filesystem>

int main(int argc, char** argv) {
  namespace pp = platoon::profiles;
  pp::ModelParameters params;
  std::filesystem::path out;
  bool check = false;
  bool summary = false;

  CLI::App app{
      "Writes the default IPG Markov loss profiles (low/medium/high density x Base/CC) "
      "derived, not measured, from the LTE-V2X mode 4 PDR table of Gonzalez-Martin et al. "
      "(IEEE TVT 2019) through a hidden Markov link model.\n\n"
      "Examples:\n"
      "  derive-profiles --out profiles/            regenerate the committed profiles\n"
      "  derive-profiles --out profiles/ --check    exit 1 if they are out of date\n"
      "  derive-profiles --summary                  print the loss split and PDRs per table\n"
      "  derive-profiles --out /tmp/p --conflict-loss 0.6 --mean-conflict-tx 5\n\n"
      "Exit status: 0 done (or up to date), 1 --check found stale files, 2 error.\n"};
  app.add_option("--out", out, "Directory to write the .textproto files into");
  app.add_flag("--summary", summary,
               "Print the loss split, PDRs and truncated tail mass of every table");
  app.add_flag("--check", check,
               "Do not write: compare with the files in --out, exit 1 if any differs");
  app.add_option("--half-duplex", params.half_duplex, "Half-duplex loss per packet")
      ->capture_default_str();
  app.add_option("--mean-conflict-tx", params.mean_conflict_tx,
                 "Mean conflict episode length in transmissions (mean SPS reselection period)")
      ->capture_default_str();
  app.add_option("--conflict-loss", params.conflict_loss,
                 "Loss probability of a packet sent while its link is in conflict")
      ->capture_default_str();
  app.add_option("--cc-range", params.cc_range_m,
                 "J2945/1 range (m) on each side within which vehicles are counted")
      ->capture_default_str();
  app.add_option("--cc-b", params.cc_vehicles_b, "J2945/1 vehicle density coefficient B")
      ->capture_default_str();
  app.add_option("--distance-step", params.distance_step_m, "Distance step of the tables (m)")
      ->capture_default_str();
  app.add_option("--distance-max", params.distance_max_m, "Largest tabulated distance (m)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  if (out.empty() && !summary) {
    fmt::print(stderr, "derive-profiles: nothing to do, give --out DIR and/or --summary\n");
    return 2;
  }
  try {
    if (summary) fmt::print("{}", pp::summary_table(params));
    if (out.empty()) return 0;
    if (check) {
      const auto stale = pp::stale_profiles(out, params);
      for (const auto& path : stale)
        fmt::print(stderr, "derive-profiles: {} is missing or out of date\n", path.string());
      return stale.empty() ? 0 : 1;
    }
    for (const auto& path : pp::write_profiles(out, params))
      fmt::print("wrote {}\n", path.string());
  } catch (const std::exception& e) {
    fmt::print(stderr, "derive-profiles: {}\n", e.what());
    return 2;
  }
  return 0;
}
