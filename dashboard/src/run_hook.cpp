#include "platoon/dashboard/run_hook.hpp"

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "platoon/dashboard/dashboard.hpp"

namespace platoon::dashboard {

namespace {

std::optional<std::string> url_line(const std::filesystem::path& log) {
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.starts_with(kUrlLinePrefix)) return line.substr(std::string(kUrlLinePrefix).size());
  return std::nullopt;
}

}  // namespace

std::function<std::optional<launcher::ChildProcess>(const launcher::ObserverContext&)>
dashboard_starter(int port, std::filesystem::path platoon_binary,
                  std::filesystem::path profiles_dir) {
  return [=](const launcher::ObserverContext& run) -> std::optional<launcher::ChildProcess> {
    const std::filesystem::path logs = run.out_dir / "logs";
    std::filesystem::create_directories(logs);
    const std::filesystem::path log = logs / "dashboard.log";
    std::filesystem::remove(log);
    std::vector<std::string> argv = {platoon_binary.string(),
                                     "dashboard",
                                     "--domain",
                                     std::to_string(run.domain_id),
                                     "--dds-config",
                                     run.dds_config_file.string(),
                                     "--scenario",
                                     std::filesystem::absolute(run.scenario_file).string(),
                                     "--port",
                                     std::to_string(port),
                                     "--profiles",
                                     std::filesystem::absolute(profiles_dir).string()};
    // A secure run: the dashboard joins as its own identity ("dashboard").
    if (!run.secure_dir.empty())
      argv.insert(argv.end(), {"--secure", std::filesystem::absolute(run.secure_dir).string()});
    launcher::ChildProcess child("dashboard", argv, log);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < deadline) {
      if (const auto url = url_line(log)) {
        std::cerr << fmt::format("[platoon] dashboard: {}\n", *url) << std::flush;
        return child;
      }
      if (const auto status = child.poll()) {
        std::cerr << fmt::format(
            "[platoon] the dashboard {}; the run goes on without it (log {})\n",
            launcher::ChildProcess::describe(*status), log.string());
        return std::nullopt;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::cerr << fmt::format(
        "[platoon] the dashboard printed no URL within 10 s; the run goes on "
        "without it (log {})\n",
        log.string());
    return std::nullopt;
  };
}

}  // namespace platoon::dashboard
