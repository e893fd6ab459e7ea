// analyzer estimate-tpm LINKS_CSV [--out PROFILE] [--gaps overflow]: IPG TPMs from a run.
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "platoon/analyzer/run_analysis.hpp"
#include "platoon/core/config_error.hpp"
#include "platoon/core/ipg_estimation.hpp"

namespace platoon::analyzer::cli {
namespace {

struct EstimateArgs {
  std::string links_csv;
  std::string out;
  std::string name = "estimated";
  std::optional<std::uint32_t> profile;
  double bin_m = 25.0;
  double step_ms = 100.0;
  std::string gaps = "truncated";

  void add_to(CLI::App& command) {
    command.add_option("LINKS_CSV", links_csv, "links.csv of a run")->required();
    command.add_option("--out", out, "also write the pooled tables as a loss profile (.textproto)");
    command.add_option("--name", name, "name of the written profile")->capture_default_str();
    command.add_option("--profile", profile, "only rows recorded under this profile id");
    command.add_option("--bin", bin_m, "distance bin of the pooled tables, m")
        ->check(process::finite_positive())
        ->capture_default_str();
    command
        .add_option("--step-ms", step_ms,
                    "the run's step (summary.json step_s): gaps are counted in it, on a grid "
                    "of 1000 ms")
        ->check(process::finite_positive())
        ->capture_default_str();
    command
        .add_option("--gaps", gaps,
                    "gaps longer than the 1000 ms grid: truncated (omitted, as in the paper) or "
                    "overflow (a state of their own, with their mean length: what a run of an "
                    "overflow profile estimates back into)")
        ->check(CLI::IsMember(core::kIpgGapsNames.names()))
        ->capture_default_str();
  }
};

int run_estimate(const EstimateArgs& args) {
  const std::vector<core::LinkRow> rows = core::read_links_csv(args.links_csv);
  TpmEstimateOptions options;
  options.profile_id = args.profile;
  options.bin_m = args.bin_m;
  options.step_ms = args.step_ms;
  options.gaps = *core::kIpgGapsNames.parse(args.gaps);
  const TpmEstimate estimate = estimate_tpm(rows, options);
  nlohmann::ordered_json report = estimate_report(estimate);
  if (estimate.profile_ids.size() > 1 && !args.profile)
    report["warning"] = "rows from several profiles pooled: split them with --profile ID";
  if (!args.out.empty()) {
    const auto profile = estimated_profile(estimate, args.name, args.links_csv);
    std::ofstream file(args.out);
    if (!file) throw core::ConfigError(args.out, "", "cannot write file");
    file << "# " << profile.provenance << "\n" << core::loss_profile_text(profile);
    file.flush();
    if (!file) throw core::ConfigError(args.out, "", "write failed");
    report["profile_file"] = args.out;
  }
  std::cout << report.dump(2) << "\n";
  return 0;
}

}  // namespace

Command add_estimate_command(CLI::App& app) {
  auto args = std::make_shared<EstimateArgs>();
  CLI::App* command = app.add_subcommand(
      "estimate-tpm", "IPG TPMs from a run's links.csv, per link and pooled by distance");
  args->add_to(*command);
  return {command, [args] { return run_estimate(*args); }};
}

}  // namespace platoon::analyzer::cli
