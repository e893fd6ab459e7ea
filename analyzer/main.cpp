// analyzer: command line front end of platoon::analyzer.
// Exit codes: 0 success, 2 bad input (file, field and reason on stderr),
// 1 any other failure.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>

#include "platoon/analyzer/memory.hpp"
#include "platoon/analyzer/case_file.hpp"
#include "platoon/analyzer/commands.hpp"
#include "platoon/analyzer/emulator_validation.hpp"
#include "platoon/analyzer/epsilon_sweep.hpp"
#include "platoon/analyzer/figures.hpp"
#include "platoon/analyzer/live.hpp"
#include "platoon/analyzer/run_analysis.hpp"
#include "platoon/analyzer/scenario_stability.hpp"
#include "platoon/core/scenario.hpp"
#include "platoon/dds/app_main.hpp"
#include "platoon/dds/cli_checks.hpp"
#include "platoon/dds/stop_signal.hpp"
#include "src/core_input.hpp"

namespace {

using namespace platoon::analyzer;

constexpr int kBadInput = 2;

// Every numeric flag: a finite number (CLI11's own checks let NaN through).
CLI::Validator fin() {
  return platoon::dds::finite_number();
}

struct CaseArgs {
  std::string file;
  bool no_decompose = false;
  bool no_lump = false;
  bool every_block = false;
  std::string method = "auto";

  void add_to(CLI::App& command) {
    command.add_option("--case", file, "case file (JSON, see case_file.hpp)")->required();
    command.add_flag("--no-decompose", no_decompose,
                     "solve the whole operator instead of its triangular blocks");
    command.add_flag("--no-lump", no_lump, "do not merge links with identical chains");
    command.add_flag("--every-block", every_block,
                     "solve every block to its own certified radius (default: stop on a block "
                     "once its radius is certified below another block's)");
    command.add_option("--method", method, "eigensolver: auto, dense or krylov")
        ->check(CLI::IsMember({"auto", "dense", "krylov"}));
  }

  MjlsCommandOptions options() const {
    MjlsCommandOptions o;
    o.decompose = !no_decompose;
    o.platoon.blocks.lump_identical_links = !no_lump;
    o.platoon.prune_dominated_blocks = !every_block;
    o.platoon.solver.method = method == "dense"    ? SolverMethod::Dense
                              : method == "krylov" ? SolverMethod::Krylov
                                                   : SolverMethod::Automatic;
    return o;
  }
};

struct SweepArgs {
  double from = 0.0;
  double to = 1.0;
  int steps = 101;
  std::string out;
  std::vector<double> link;
  unsigned vehicles = 5;
  std::string topology = "APLF";

  void add_to(CLI::App& command) {
    command.add_option("--from", from, "first eps")->check(fin())->capture_default_str();
    command.add_option("--to", to, "last eps")->check(fin())->capture_default_str();
    command.add_option("--steps", steps, "number of eps values")->capture_default_str();
    command.add_option("--out", out, "CSV file (eps,rho_markov,r2); stdout if not given");
    command
        .add_option("--link", link,
                    "p_dd p_du p_ud p_uu of every comm link (default 0.1 0.9 0.9 0.1)")
        ->check(fin())
        ->expected(4);
    command.add_option("--vehicles", vehicles, "platoon size")->capture_default_str();
    command.add_option("--topology", topology, "PF, PLF, APLF, TPF, BD or BDL")
        ->capture_default_str();
  }

  ConsensusExample example() const {
    ConsensusExample e;
    e.vehicles = vehicles;
    const auto t = topology_from_string(topology);
    if (!t || *t == Topology::Custom)
      throw InputError("command line", "--topology", "unknown topology \"" + topology + "\"");
    e.topology = *t;
    if (!link.empty()) {
      try {
        (void)gilbert_chain({link[0], link[1], link[2], link[3]});
      } catch (const std::invalid_argument& error) {
        throw InputError("command line", "--link", error.what());
      }
      e.link = {link[0], link[1], link[2], link[3]};
    }
    return e;
  }
};

int run_mjls(const CaseArgs& args) {
  std::cout << mjls_report(load_case(args.file), args.options()).dump(2) << "\n";
  return 0;
}

int run_drop_variant(const CaseArgs& args, unsigned max_n0) {
  std::cout << drop_variant_report(load_case(args.file), max_n0, args.options()).dump(2) << "\n";
  return 0;
}

int run_epsilon_sweep(const SweepArgs& args) {
  const ConsensusExample example = args.example();
  std::vector<SweepPoint> sweep;
  try {
    sweep = epsilon_sweep(example, args.from, args.to, args.steps);
  } catch (const std::invalid_argument& error) {
    throw InputError("command line", "--from/--to/--steps", error.what());
  }
  const auto crossings = find_crossings(example, sweep);
  if (args.out.empty()) {
    write_sweep_csv(std::cout, sweep);
    for (const auto& c : crossings)
      std::cerr << fmt::format("crossing: eps = {:.10g}, rho = {:.10g}\n", c.epsilon, c.rho);
    return 0;
  }
  std::ofstream csv(args.out);
  if (!csv) throw InputError(args.out, "", "cannot write file");
  write_sweep_csv(csv, sweep);
  const nlohmann::ordered_json summary{{"csv", args.out},
                                       {"vehicles", example.vehicles},
                                       {"topology", to_string(example.topology)},
                                       {"link", example.link.as_array()},
                                       {"points", sweep.size()},
                                       {"crossings", crossings_json(crossings)}};
  std::cout << summary.dump(2) << "\n";
  return 0;
}

struct StabilityArgs {
  std::string scenario;
  bool sweep = false;
  std::string profiles = "profiles";
  std::string chain = "gilbert";
  std::string sweep_chain = "gilbert";
  std::optional<double> kp, kd;

  void add_to(CLI::App& command) {
    command.add_option("SCENARIO", scenario, "scenario file (Protobuf text)")->required();
    command.add_flag("--sweep", sweep, "also sweep gap 25..175 m x density x Base/CC");
    command.add_option("--profiles", profiles, "directory of <density>-<base|cc>.textproto")
        ->capture_default_str();
    command
        .add_option("--chain", chain,
                    "IPG links as their Gilbert fit (fast) or the exact lifted chain (slow: ~35 s "
                    "for N = 5)")
        ->check(CLI::IsMember({"lifted", "gilbert"}))
        ->capture_default_str();
    command.add_option("--sweep-chain", sweep_chain, "same, for the sweep")
        ->check(CLI::IsMember({"lifted", "gilbert"}))
        ->capture_default_str();
    command.add_option("--kp", kp, "override the scenario's Kp")->check(fin());
    command.add_option("--kd", kd, "override the scenario's Kd")->check(fin());
  }
};

int run_stability(const StabilityArgs& args) {
  StabilityOptions options;
  options.sweep = args.sweep;
  options.profiles_dir = args.profiles;
  options.ipg_chain = args.chain == "lifted" ? IpgChainKind::Lifted : IpgChainKind::Gilbert;
  options.sweep_chain = args.sweep_chain == "lifted" ? IpgChainKind::Lifted : IpgChainKind::Gilbert;
  options.kp = args.kp;
  options.kd = args.kd;
  std::cout << stability_report(args.scenario, options).dump(2) << "\n";
  return 0;
}

struct EstimateArgs {
  std::string links_csv;
  std::string out;
  std::string name = "estimated";
  std::optional<std::uint32_t> profile;
  double bin_m = 25.0;

  void add_to(CLI::App& command) {
    command.add_option("LINKS_CSV", links_csv, "links.csv of a run")->required();
    command.add_option("--out", out, "also write the pooled tables as a loss profile (.textproto)");
    command.add_option("--name", name, "name of the written profile")->capture_default_str();
    command.add_option("--profile", profile, "only rows recorded under this profile id");
    command.add_option("--bin", bin_m, "distance bin of the pooled tables, m")
        ->check(platoon::dds::finite_positive())
        ->capture_default_str();
  }
};

int run_estimate(const EstimateArgs& args) {
  const std::vector<platoon::core::LinkRow> rows =
      core_input([&] { return platoon::core::read_links_csv(args.links_csv); });
  TpmEstimateOptions options;
  options.profile_id = args.profile;
  options.bin_m = args.bin_m;
  const TpmEstimate estimate = estimate_tpm(rows, options);
  nlohmann::ordered_json report = estimate_report(estimate);
  if (estimate.profile_ids.size() > 1 && !args.profile)
    report["warning"] = "rows from several profiles pooled: split them with --profile ID";
  if (!args.out.empty()) {
    const auto profile = estimated_profile(estimate, args.name, args.links_csv);
    std::ofstream file(args.out);
    if (!file) throw InputError(args.out, "", "cannot write file");
    file << "# " << profile.provenance << "\n" << platoon::core::loss_profile_text(profile);
    report["profile_file"] = args.out;
  }
  std::cout << report.dump(2) << "\n";
  return 0;
}

struct ValidateArgs {
  std::string scenario;
  unsigned runs = 2000;
  unsigned batches = 20;
  std::vector<std::uint32_t> fit;
  std::optional<double> kp, kd;
  std::string chain = "lifted";
  bool no_progress = false;

  void add_to(CLI::App& command) {
    command.add_option("SCENARIO", scenario, "scenario with controller.stale_policy: STALE_DROP")
        ->required();
    command.add_option("--runs", runs, "Monte Carlo runs (seeds seed .. seed + runs - 1)")
        ->capture_default_str();
    command.add_option("--batches", batches, "batches for the Monte Carlo error")
        ->capture_default_str();
    command.add_option("--fit", fit, "FROM TO: steps of the log-linear fit (default last 3/4)")
        ->expected(2);
    command.add_option("--kp", kp, "override the scenario's Kp")->check(fin());
    command.add_option("--kd", kd, "override the scenario's Kd")->check(fin());
    command.add_option("--chain", chain, "IPG links for rho(S): lifted (exact) or gilbert")
        ->check(CLI::IsMember({"lifted", "gilbert"}))
        ->capture_default_str();
    command.add_flag("--no-progress", no_progress, "no progress line on stderr");
  }
};

int run_validate(const ValidateArgs& args) {
  ValidationOptions o;
  o.runs = args.runs;
  o.batches = args.batches;
  if (!args.fit.empty()) {
    o.fit_from = args.fit[0];
    o.fit_to = args.fit[1];
  }
  o.stability.kp = args.kp;
  o.stability.kd = args.kd;
  o.stability.ipg_chain = args.chain == "lifted" ? IpgChainKind::Lifted : IpgChainKind::Gilbert;
  if (!args.no_progress) {
    o.progress = [](unsigned done, unsigned total) {
      if (done % 50 == 0 || done == total)
        std::cerr << fmt::format("\rrun {}/{}", done, total) << (done == total ? "\n" : "");
    };
  }
  const DecayValidation v = validate_decay_rate(args.scenario, o);
  std::cout << v.report().dump(2) << "\n";
  return v.agrees() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  platoon::analyzer::reuse_freed_memory();
  CLI::App app{"platoon analyzer: mean-square stability of the platoon MJLS (DESIGN.md s5)"};
  app.require_subcommand(1);

  CaseArgs mjls_args;
  auto* mjls =
      app.add_subcommand("mjls", "rho(S), R2, stationary law and certificate of a case file");
  mjls_args.add_to(*mjls);

  CaseArgs drop_args;
  unsigned max_n0 = 200;
  auto* drop = app.add_subcommand(
      "drop-variant",
      "Proposition 1: smallest n0 with rho(((P^n0)^T (x) I) D) < 1 and its rate price");
  drop_args.add_to(*drop);
  drop->add_option("--max-n0", max_n0, "search n0 = 1 .. this")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  SweepArgs sweep_args;
  auto* sweep = app.add_subcommand("epsilon-sweep",
                                   "Sec. IV-E counterexample: Markov rho(S) and R2 over eps");
  sweep_args.add_to(*sweep);

  StabilityArgs stability_args;
  auto* stability =
      app.add_subcommand("stability", "rho(S) and R2 of a scenario's channel (and a sweep)");
  stability_args.add_to(*stability);

  EstimateArgs estimate_args;
  auto* estimate = app.add_subcommand(
      "estimate-tpm", "IPG TPMs from a run's links.csv, per link and pooled by distance");
  estimate_args.add_to(*estimate);

  std::string metrics_dir;
  std::optional<double> metrics_gap;
  auto* metrics = app.add_subcommand("metrics", "Section V metrics of a run directory");
  metrics->add_option("DIR", metrics_dir, "a run's output directory (states.csv, summary.json)")
      ->required();
  metrics->add_option("--gap", metrics_gap, "desired gap, m (default: from summary.json)")
      ->check(platoon::dds::finite_positive());

  ValidateArgs validate_args;
  auto* validate = app.add_subcommand(
      "validate",
      "rho(S) against the decay of E||e_k||^2 over the emulator's runs (exit 1 if not)");
  validate_args.add_to(*validate);

  FiguresOptions figures_options;
  std::string figures_out;
  bool no_plot = false, figures_quiet = false;
  auto* figures = app.add_subcommand(
      "figures", "the paper's Fig. 2, 3, 5, 6, 7 as PNG + CSV and an index.html report");
  figures->add_option("--out", figures_out, "output directory")->required();
  figures
      ->add_option("--scenarios", figures_options.scenarios_dir,
                   "directory of ideal/best/worst.textproto")
      ->capture_default_str();
  figures
      ->add_option("--profiles", figures_options.profiles_dir,
                   "directory of <density>-<base|cc>.textproto")
      ->capture_default_str();
  figures->add_option("--kp", figures_options.kp, "Fig. 5 Kp (default: the worst scenario's)")
      ->check(fin());
  figures->add_option("--kd", figures_options.kd, "Fig. 5 Kd (default: the worst scenario's)")
      ->check(fin());
  figures->add_option("--calibration", figures_options.calibration_csv,
                      "also plot a `profile-gen calibrate` calibration.csv against the table");
  figures->add_flag("--no-plot", no_plot, "write CSV and gnuplot scripts, do not run gnuplot");
  figures->add_flag("--no-progress", figures_quiet, "no progress lines on stderr");

  LiveOptions live_options;
  std::string live_dds_file, live_scenario, live_record;
  unsigned live_interval_ms = 1000, live_timeout_s = 0;
  bool live_no_clear = false;
  auto* live = app.add_subcommand(
      "live", "join a running platoon: spacing, speed, acceleration, per-link PDR and IPGs");
  platoon::dds::add_dds_options(*live, live_options.domain_id, live_dds_file);
  // DDS Security: live runs the recorder (launcher::Recorder), so it joins as
  // the "recorder" identity, whose permissions are exactly the recorder's.
  platoon::dds::SecurityOptions live_security;
  platoon::dds::add_security_options(*live, live_security);
  live->add_option("--scenario", live_scenario,
                   "the scenario the platoon runs (spacing errors, and a checked recording)");
  live->add_option("--record", live_record, "write states.csv, links.csv (and summary.json) here");
  live->add_option("--interval-ms", live_interval_ms, "screen refresh")->capture_default_str();
  live->add_option("--timeout", live_timeout_s, "give up after this many seconds (0: never)");
  live->add_flag("--no-clear", live_no_clear, "print frames one after another (logs, pipes)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : kBadInput;
  }

  try {
    if (mjls->parsed()) return run_mjls(mjls_args);
    if (drop->parsed()) return run_drop_variant(drop_args, max_n0);
    if (sweep->parsed()) return run_epsilon_sweep(sweep_args);
    if (stability->parsed()) return run_stability(stability_args);
    if (estimate->parsed()) return run_estimate(estimate_args);
    if (metrics->parsed()) {
      std::cout << run_metrics(metrics_dir, MetricsOptions{metrics_gap}).dump(2) << "\n";
      return 0;
    }
    if (validate->parsed()) return run_validate(validate_args);
    if (live->parsed()) {
      platoon::dds::install_stop_signal_handlers();
      live_options.dds_config_xml =
          platoon::dds::dds_config(live_dds_file, live_security, "recorder");
      if (!live_scenario.empty()) live_options.scenario = live_scenario;
      if (!live_record.empty()) live_options.record_dir = live_record;
      live_options.interval = std::chrono::milliseconds(live_interval_ms);
      if (live_timeout_s > 0) live_options.timeout = std::chrono::seconds(live_timeout_s);
      live_options.clear_screen = !live_no_clear && isatty(STDOUT_FILENO) != 0;
      return run_live(live_options);
    }
    if (figures->parsed()) {
      figures_options.out = figures_out;
      figures_options.plot = !no_plot;
      if (!figures_quiet)
        figures_options.progress = [](const std::string& what) { std::cerr << what << "\n"; };
      const auto result = make_figures(figures_options);
      std::cout << nlohmann::ordered_json{{"out", figures_out},
                                          {"index", figures_out + "/index.html"},
                                          {"claims", result["claims"]}}
                       .dump(2)
                << "\n";
      return 0;
    }
  } catch (const InputError& error) {
    std::cerr << "analyzer: " << error.what() << "\n";
    return kBadInput;
  } catch (const platoon::core::ConfigError& error) {  // e.g. a broken --secure PKI
    std::cerr << "analyzer: " << error.what() << "\n";
    return kBadInput;
  } catch (const std::exception& error) {
    std::cerr << "analyzer: error: " << error.what() << "\n";
    return 1;
  }
  return 1;
}
