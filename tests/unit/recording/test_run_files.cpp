// The files a recording streams are byte for byte what the one-shot writers
// give for the same rows, and the accumulated summary numbers match.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "platoon/core/channel_world.hpp"
#include "platoon/core/scenario.hpp"
#include "platoon/recording/run_files.hpp"
#include "platoon/recording/summary.hpp"

namespace platoon::recording {
namespace {

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(RunFiles, StreamedFilesEqualTheOneShotWritersAndTheSummaryMatchesTheRows) {
  const core::Scenario s = core::load_scenario(PLATOON_SOURCE_DIR "/scenarios/worst.textproto");
  const core::RunRecord run = core::simulate_in_process(s);
  const auto dir = std::filesystem::temp_directory_path() / "platoon-run-files-test";
  std::filesystem::remove_all(dir);
  {
    RunFiles files(dir / "streamed", s);
    const std::size_t n = s.vehicles, m = s.links().size();
    for (std::size_t k = 0; k < s.steps(); ++k) {
      files.add_step(std::span(run.states).subspan(k * n, n),
                     std::span(run.links).subspan(k * m, m));
      if (k % 100 == 0) files.flush();
    }
    files.flush();
    EXPECT_EQ(files.steps(), s.steps());
    EXPECT_EQ(files.accounting().tx, run.counters.tx);
    EXPECT_EQ(files.accounting().delivered, run.counters.delivered);
    const core::PlatoonMetrics batch =
        core::compute_metrics(run.states, s.vehicles, s.desired_gap_m);
    const core::PlatoonMetrics streamed = files.metrics();
    EXPECT_EQ(streamed.mean_abs_spacing_error_m, batch.mean_abs_spacing_error_m);
    EXPECT_EQ(streamed.mean_speed_diff_mps, batch.mean_speed_diff_mps);
    EXPECT_EQ(streamed.max_abs_spacing_error_m, batch.max_abs_spacing_error_m);
    const auto summary = make_summary(s, files, RunTiming{});
    EXPECT_EQ(summary["states"], run.states.size());
    EXPECT_TRUE(summary["recording"]["complete"].get<bool>());
    write_summary(files.dir(), summary);
    EXPECT_EQ(nlohmann::json::parse(read(dir / "streamed" / "summary.json"))["tx"],
              run.counters.tx);
  }
  core::write_states_csv(dir / "states.csv", run.states);
  core::write_links_csv(dir / "links.csv", run.links);
  EXPECT_EQ(read(dir / "streamed" / "states.csv"), read(dir / "states.csv"));
  EXPECT_EQ(read(dir / "streamed" / "links.csv"), read(dir / "links.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "streamed" / ".summary.json.partial"));
  std::filesystem::remove_all(dir);
}

// Without a flush() the rows go to the files once kPendingBytes of them wait,
// in whole steps, so the memory a recording holds does not grow with the
// rate of rows.
TEST(RunFiles, RowsGoToTheFilesInWholeStepsOnceABufferOfThemWaits) {
  core::Scenario s = core::load_scenario(PLATOON_SOURCE_DIR "/scenarios/worst.textproto");
  s.duration_s = 240.0;  // about 1.2 MB of rows
  const core::RunRecord run = core::simulate_in_process(s);
  const auto dir = std::filesystem::temp_directory_path() / "platoon-run-files-bounded";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  core::write_states_csv(dir / "states.csv", run.states);
  core::write_links_csv(dir / "links.csv", run.links);
  const std::string all_states = read(dir / "states.csv"), all_links = read(dir / "links.csv");
  ASSERT_GT(all_states.size() + all_links.size(), 2 * RunFiles::kPendingBytes)
      << "the scenario must give more rows than the buffer holds";
  // Bytes of each file up to the end of step k: its header line and the
  // rows of steps 0..k.
  const auto step_ends = [](const std::string& text, std::size_t rows_per_step) {
    std::vector<std::size_t> ends;
    std::size_t line = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] != '\n') continue;
      if (line > 0 && line % rows_per_step == 0) ends.push_back(i + 1);
      ++line;
    }
    return ends;
  };
  const std::size_t n = s.vehicles, m = s.links().size();
  const std::vector<std::size_t> state_ends = step_ends(all_states, n);
  const std::vector<std::size_t> link_ends = step_ends(all_links, m);
  ASSERT_EQ(state_ends.size(), s.steps());
  ASSERT_EQ(link_ends.size(), s.steps());

  RunFiles files(dir / "streamed", s);
  std::size_t writes = 0;
  std::size_t written_before =  // the headers
      read(dir / "streamed" / "states.csv").size() + read(dir / "streamed" / "links.csv").size();
  for (std::size_t k = 0; k < s.steps(); ++k) {
    files.add_step(std::span(run.states).subspan(k * n, n), std::span(run.links).subspan(k * m, m));
    const std::size_t states = std::filesystem::file_size(dir / "streamed" / "states.csv");
    const std::size_t links = std::filesystem::file_size(dir / "streamed" / "links.csv");
    if (states + links > written_before) {
      // A prefix of each whole file, and both end with the same whole step.
      ASSERT_EQ(all_states.compare(0, states, read(dir / "streamed" / "states.csv")), 0) << k;
      ASSERT_EQ(all_links.compare(0, links, read(dir / "streamed" / "links.csv")), 0) << k;
      const auto state_step = std::find(state_ends.begin(), state_ends.end(), states);
      const auto link_step = std::find(link_ends.begin(), link_ends.end(), links);
      ASSERT_NE(state_step, state_ends.end()) << "states.csv ends inside a step at step " << k;
      ASSERT_NE(link_step, link_ends.end()) << "links.csv ends inside a step at step " << k;
      ASSERT_EQ(state_step - state_ends.begin(), link_step - link_ends.begin()) << "step " << k;
      ++writes;
      written_before = states + links;
    }
    const std::size_t waiting = state_ends[k] + link_ends[k] - states - links;
    ASSERT_LT(waiting, RunFiles::kPendingBytes) << "step " << k;
  }
  EXPECT_GE(writes, 2u);
  files.flush();
  EXPECT_EQ(read(dir / "streamed" / "states.csv"), all_states);
  EXPECT_EQ(read(dir / "streamed" / "links.csv"), all_links);
  std::filesystem::remove_all(dir);
}

TEST(RunFiles, AFolderThatCannotBeWrittenIsABadInputNamingIt) {
  const core::Scenario s = core::load_scenario(PLATOON_SOURCE_DIR "/scenarios/best.textproto");
  try {
    RunFiles files("/proc/platoon-cannot-write-here", s);
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/proc/platoon-cannot-write-here"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace platoon::recording
