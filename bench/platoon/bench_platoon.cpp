// Lockstep wall time per step of the real multi-process platoon for N = 5, 20
// and 50 vehicles, with the same machine's DDS round trip from ddsperf measured
// in the same run as the yardstick. Run by hand (Release build):
//   build/release/bin/bench-platoon [--vehicles 5,20,50] [--seconds 60] [--out DIR]
// Prints a Markdown table for the README.
#include <fmt/format.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "platoon/dds/participant.hpp"
#include "platoon/launcher/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using platoon::launcher::ChildProcess;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int wait_exit(ChildProcess& child) {
  for (;;) {
    if (auto s = child.poll()) return WIFEXITED(*s) ? WEXITSTATUS(*s) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Median one-way latency ddsperf prints (half the round trip), in us.
double ddsperf_one_way_us(const fs::path& dir, int domain) {
  const std::string xml = platoon::dds::loopback_config_xml();
  setenv("CYCLONEDDS_URI", xml.c_str(), 1);
  ChildProcess pong("pong", {"/usr/bin/ddsperf", "-i", std::to_string(domain), "-D", "6", "pong"},
                    dir / "pong.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ChildProcess ping("ping", {"/usr/bin/ddsperf", "-i", std::to_string(domain), "-D", "5", "ping"},
                    dir / "ping.log");
  wait_exit(ping);
  pong.terminate();
  unsetenv("CYCLONEDDS_URI");
  const std::regex median(R"(50% ([0-9.]+)us)");
  double last = 0.0;
  const std::string text = slurp(dir / "ping.log");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), median);
       it != std::sregex_iterator(); ++it) {
    last = std::stod((*it)[1]);
  }
  return last;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"bench-platoon: lockstep wall time per step vs the DDS round trip"};
  std::vector<unsigned> sizes = {5, 20, 50};
  double seconds = 60.0;
  std::string out = "out/bench-platoon";
  cli.add_option("--vehicles", sizes, "platoon sizes")->delimiter(',');
  cli.add_option("--seconds", seconds, "simulated seconds per run");
  cli.add_option("--out", out, "work directory");
  CLI11_PARSE(cli, argc, argv);

  const fs::path bin = fs::canonical("/proc/self/exe").parent_path();
  const fs::path dir = fs::absolute(out);
  fs::create_directories(dir);
  const fs::path profile = fs::path(PLATOON_SOURCE_DIR) / "profiles" / "high-cc.textproto";

  const double one_way_us = ddsperf_one_way_us(dir, 198);
  const double rtt_us = 2.0 * one_way_us;
  std::cout << fmt::format("ddsperf on loopback: median round trip {:.1f} us\n\n", rtt_us);
  std::cout << "| vehicles | comm links | steps | wall s | ms/step | x real time | "
               "DDS round trips/step |\n|---|---|---|---|---|---|---|\n";
  int domain = 190;
  for (unsigned n : sizes) {
    const fs::path scenario = dir / fmt::format("n{}.textproto", n);
    std::ofstream(scenario) << fmt::format(
        "name: \"bench-n{}\"\nvehicles: {}\nduration_s: {}\nseed: 1\ndesired_gap_m: 25\n"
        "channel {{ ipg_markov {{ profile_file: \"{}\" }} }}\n",
        n, n, seconds, profile.string());
    const fs::path run_dir = dir / fmt::format("run-n{}", n);
    ChildProcess run("platoon",
                     {(bin / "platoon").string(), "run", scenario.string(), "--out",
                      run_dir.string(), "--domain", std::to_string(domain++), "--no-progress"},
                     dir / fmt::format("run-n{}.log", n));
    if (wait_exit(run) != 0) {
      std::cerr << "run failed:\n" << slurp(dir / fmt::format("run-n{}.log", n));
      return 1;
    }
    const auto s = nlohmann::json::parse(slurp(run_dir / "summary.json"));
    const double ms_per_step = s["wall_ms_per_step"];
    std::cout << fmt::format("| {} | {} | {} | {:.3f} | {:.3f} | {:.0f} | {:.1f} |\n", n,
                             s["comm_links"].get<unsigned>(), s["steps"].get<unsigned>(),
                             s["wall_seconds"].get<double>(), ms_per_step,
                             s["real_time_factor"].get<double>(), 1e3 * ms_per_step / rtt_us);
  }
  return 0;
}
