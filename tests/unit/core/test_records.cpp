#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "platoon/core/channel_world.hpp"
#include "platoon/core/records.hpp"
#include "platoon/core/scenario.hpp"

namespace platoon::core {
namespace {

namespace fs = std::filesystem;

class Records : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("platoon_records_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  template <typename F>
  static ConfigError error_of(F&& f) {
    try {
      f();
    } catch (const ConfigError& e) {
      return e;
    }
    ADD_FAILURE() << "no ConfigError";
    return ConfigError("", "", "");
  }
  fs::path dir_;
};

bool same(const StateRow& a, const StateRow& b) {
  return a.step == b.step && a.vehicle == b.vehicle && a.x_m == b.x_m && a.v_mps == b.v_mps &&
         a.a_mps2 == b.a_mps2 && a.u_mps2 == b.u_mps2;
}
bool same(const LinkRow& a, const LinkRow& b) {
  return a.step == b.step && a.sender == b.sender && a.receiver == b.receiver && a.seq == b.seq &&
         a.outcome == b.outcome && a.reason == b.reason && a.ipg_state == b.ipg_state &&
         a.distance_m == b.distance_m && a.itt_ms == b.itt_ms && a.profile_id == b.profile_id;
}

TEST(RecordsFormat, HeadersAndRows) {
  EXPECT_EQ(states_csv_header(), "step,vehicle,x,v,a,u");
  EXPECT_EQ(links_csv_header(),
            "step,sender,receiver,seq,outcome,reason,ipg_state,distance_m,itt_ms,profile");
  EXPECT_EQ(format_state_row({12, 3, -75.5, 20.0, -0.125, 1.0 / 3.0}),
            "12,3,-75.500000,20.000000,-0.125000,0.333333");
  EXPECT_EQ(format_link_row({7, 0, 2, 7, LinkOutcome::Erased, LossReason::IpgGap, 4, 50.25}),
            "7,0,2,7,erased,ipg_gap,4,50.250000,100,0");
  EXPECT_EQ(
      format_link_row({8, 1, 3, 9, LinkOutcome::Unmodeled, LossReason::DeadlineMiss, 0, 1, 240, 3}),
      "8,1,3,9,unmodeled,deadline_miss,0,1.000000,240,3");
  EXPECT_EQ(std::string(to_string(LinkOutcome::Delivered)), "delivered");
}

// The recorder's hot path appends whole lines to what it has pending.
TEST(RecordsFormat, AppendAddsWholeLinesAfterWhatIsThere) {
  std::string pending = "kept\n";
  append_state_line(pending, {12, 3, -75.5, 20.0, -0.125, 1.0 / 3.0});
  append_link_line(pending, {7, 0, 2, 7, LinkOutcome::Erased, LossReason::IpgGap, 4, 50.25});
  EXPECT_EQ(pending,
            "kept\n12,3,-75.500000,20.000000,-0.125000,0.333333\n"
            "7,0,2,7,erased,ipg_gap,4,50.250000,100,0\n");
}

// The compiled formats give the bytes the runtime ones gave (the traces of
// older runs compare byte for byte): halfway and tiny values, negative zero.
TEST(RecordsFormat, CompiledFormatsRoundAsTheRuntimeFormat) {
  for (const double v : {0.0000005, 0.0000015, 2.5e-7, -0.0000004, -1e-300, -0.0, 1e9, 123.4565,
                         0.1 + 0.2, 1.0 / 3.0}) {
    EXPECT_EQ(format_state_row({0, 0, v, v, v, v}),
              fmt::format("0,0,{:.6f},{:.6f},{:.6f},{:.6f}", v, v, v, v))
        << v;
  }
}

TEST_F(Records, StatesRoundTripSorted) {
  const std::vector<StateRow> rows = {
      {1, 1, -24.5, 20.25, 0.5, 0.5},
      {0, 1, -25.0, 20.0, 0.0, 0.25},
      {1, 0, 2.0, 20.0, 0.0, 0.0},
      {0, 0, 0.0, 20.0, 0.0, 0.0},
  };
  const fs::path file = dir_ / "states.csv";
  write_states_csv(file, rows);
  EXPECT_EQ(slurp(file),
            "step,vehicle,x,v,a,u\n"
            "0,0,0.000000,20.000000,0.000000,0.000000\n"
            "0,1,-25.000000,20.000000,0.000000,0.250000\n"
            "1,0,2.000000,20.000000,0.000000,0.000000\n"
            "1,1,-24.500000,20.250000,0.500000,0.500000\n");
  const std::vector<StateRow> back = read_states_csv(file);
  ASSERT_EQ(back.size(), 4u);
  EXPECT_TRUE(same(back[0], rows[3]));
  EXPECT_TRUE(same(back[1], rows[1]));
  EXPECT_TRUE(same(back[2], rows[2]));
  EXPECT_TRUE(same(back[3], rows[0]));
}

TEST_F(Records, LinksRoundTripSorted) {
  const std::vector<LinkRow> rows = {
      {1, 2, 4, 1, LinkOutcome::Delivered, LossReason::None, 1, 50.0},
      {1, 0, 4, 1, LinkOutcome::Erased, LossReason::GeBad, 0, 100.0},
      {0, 1, 3, 0, LinkOutcome::Erased, LossReason::Trace, 0, 50.5},
      {0, 0, 2, 0, LinkOutcome::Unmodeled, LossReason::DdsGap, 0, 50.125},
      {1, 0, 2, 1, LinkOutcome::Erased, LossReason::NotScheduled, 10, 49.0, 160, 2},
  };
  const fs::path file = dir_ / "links.csv";
  write_links_csv(file, rows);
  EXPECT_EQ(slurp(file),
            "step,sender,receiver,seq,outcome,reason,ipg_state,distance_m,itt_ms,profile\n"
            "0,0,2,0,unmodeled,dds_gap,0,50.125000,100,0\n"
            "0,1,3,0,erased,trace,0,50.500000,100,0\n"
            "1,0,2,1,erased,not_scheduled,10,49.000000,160,2\n"
            "1,0,4,1,erased,ge_bad,0,100.000000,100,0\n"
            "1,2,4,1,delivered,none,1,50.000000,100,0\n");
  const std::vector<LinkRow> back = read_links_csv(file);
  ASSERT_EQ(back.size(), 5u);
  EXPECT_TRUE(same(back[0], rows[3]));
  EXPECT_TRUE(same(back[1], rows[2]));
  EXPECT_TRUE(same(back[2], rows[4]));
  EXPECT_TRUE(same(back[3], rows[1]));
  EXPECT_TRUE(same(back[4], rows[0]));
}

TEST_F(Records, EmptyFileOnlyHeader) {
  write_links_csv(dir_ / "l.csv", {});
  EXPECT_TRUE(read_links_csv(dir_ / "l.csv").empty());
  // CRLF line endings are accepted.
  const fs::path crlf = write("crlf.csv", "step,vehicle,x,v,a,u\r\n0,0,1,2,3,4\r\n");
  ASSERT_EQ(read_states_csv(crlf).size(), 1u);
  EXPECT_EQ(read_states_csv(crlf)[0].u_mps2, 4.0);
}

TEST_F(Records, BadHeader) {
  const fs::path file = write("s.csv", "step,vehicle,x,v,a\n0,0,1,2,3\n");
  const ConfigError e = error_of([&] { read_states_csv(file); });
  EXPECT_EQ(e.file(), file.string());
  EXPECT_EQ(e.field(), "line 1");
  EXPECT_NE(e.reason().find("expected 'step,vehicle,x,v,a,u'"), std::string::npos) << e.reason();
  EXPECT_EQ(error_of([&] { read_links_csv(file); }).field(), "line 1");
  EXPECT_EQ(error_of([&] { read_states_csv(write("empty.csv", "")); }).field(), "line 1");
}

TEST_F(Records, BadFields) {
  const std::string h = states_csv_header() + "\n";
  const auto state_error = [&](const std::string& body) {
    const fs::path file = write("s.csv", h + body);
    return error_of([&] { read_states_csv(file); });
  };
  EXPECT_EQ(state_error("0,0,1,2,3,4\n0,1,abc,2,3,4\n").field(), "line 3 column x");
  EXPECT_EQ(state_error("0,0,1,2,3,4\n0,1,abc,2,3,4\n").reason(), "'abc' is not a number");
  EXPECT_EQ(state_error("-1,0,1,2,3,4\n").field(), "line 2 column step");
  EXPECT_EQ(state_error("0,x,1,2,3,4\n").field(), "line 2 column vehicle");
  EXPECT_EQ(state_error("0,0,1,2,3,nan\n").field(), "line 2 column u");
  EXPECT_EQ(state_error("0,0,1,2,3,4.5e\n").field(), "line 2 column u");
  EXPECT_EQ(state_error("0,0,1,2,,4\n").field(), "line 2 column a");
  EXPECT_EQ(state_error("0,0,1,2,3\n").field(), "line 2");
  EXPECT_EQ(state_error("0,0,1,2,3\n").reason(), "has 5 fields, expected 6");
  EXPECT_EQ(state_error("0,0,1,2,3,4,5\n").field(), "line 2");
  EXPECT_EQ(state_error("0,0,1,2,3,4\n\n0,1,1,2,3,4\n").field(), "line 3");
  EXPECT_EQ(state_error("4294967296,0,1,2,3,4\n").field(), "line 2 column step");

  const std::string lh = links_csv_header() + "\n";
  const auto link_error = [&](const std::string& body) {
    const fs::path file = write("l.csv", lh + body);
    return error_of([&] { read_links_csv(file); });
  };
  EXPECT_EQ(link_error("0,0,2,0,maybe,none,0,1.0,100,0\n").field(), "line 2 column outcome");
  EXPECT_EQ(link_error("0,0,2,0,erased,gremlins,0,1.0,100,0\n").field(), "line 2 column reason");
  EXPECT_EQ(link_error("0,0,2,0,erased,iid,256,1.0,100,0\n").field(), "line 2 column ipg_state");
  EXPECT_EQ(link_error("0,0,2,0,erased,iid,3,inf,100,0\n").field(), "line 2 column distance_m");
  EXPECT_EQ(link_error("0,0,-2,0,erased,iid,3,1,100,0\n").field(), "line 2 column receiver");
  EXPECT_EQ(link_error("0,0,2,q,erased,iid,3,1,100,0\n").field(), "line 2 column seq");
  EXPECT_EQ(link_error("0,0,2,0,erased,iid,3,1,70000,0\n").field(), "line 2 column itt_ms");
  EXPECT_EQ(link_error("0,0,2,0,erased,iid,3,1,100,x\n").field(), "line 2 column profile");
  EXPECT_EQ(link_error("0,0,2,0,erased,iid,3,1\n").field(), "line 2") << "the old 8 columns";

  const ConfigError missing = error_of([&] { read_links_csv(dir_ / "nope.csv"); });
  EXPECT_EQ(missing.file(), (dir_ / "nope.csv").string());
  EXPECT_NE(missing.reason().find("cannot open"), std::string::npos);
}

TEST(Metrics, HandComputedExample) {
  // N = 3, r = 10, two steps, given out of order.
  const std::vector<StateRow> rows = {
      {1, 2, -1.0, 10.0, 0.5, 0.0}, {0, 0, 20.0, 10.0, 0.0, 0.0}, {0, 2, 0.0, 8.0, -1.0, 0.0},
      {1, 0, 21.0, 10.0, 0.5, 0.0}, {0, 1, 9.0, 9.0, 1.0, 0.0},   {1, 1, 12.0, 10.0, 0.5, 0.0},
  };
  // step 0: spacing |20-9-10| = 1, |9-0-10| = 1; speed 10-8 = 2; accel 1-(-1) = 2
  // step 1: spacing |21-12-10| = 1, |12+1-10| = 3; speed 0; accel 0
  const PlatoonMetrics m = compute_metrics(rows, 3, 10.0);
  EXPECT_DOUBLE_EQ(m.mean_abs_spacing_error_m, 1.5);
  EXPECT_DOUBLE_EQ(m.max_abs_spacing_error_m, 3.0);
  EXPECT_DOUBLE_EQ(m.mean_speed_diff_mps, 1.0);
  EXPECT_DOUBLE_EQ(m.mean_accel_diff_mps2, 1.0);
}

TEST(Metrics, PerFollowerHandComputed) {
  // Same rows as HandComputedExample, T = 0.5 s.
  const std::vector<StateRow> rows = {
      {1, 2, -1.0, 10.0, 0.5, 0.0}, {0, 0, 20.0, 10.0, 0.0, 0.0}, {0, 2, 0.0, 8.0, -1.0, 0.0},
      {1, 0, 21.0, 10.0, 0.5, 0.0}, {0, 1, 9.0, 9.0, 1.0, 0.0},   {1, 1, 12.0, 10.0, 0.5, 0.0},
  };
  MetricsSetup setup{3, 10.0, 0.5, ControllerParams{}};
  setup.controller.topology = Topology::APLF;  // comm link 0 -> 2
  setup.controller.stale_policy = StalePolicy::Drop;
  // 0 -> 2 delivered at step 0 only.
  const std::vector<LinkRow> links = {
      {0, 0, 2, 0, LinkOutcome::Delivered, LossReason::None, 1, 20.0, 500, 0},
      {1, 0, 2, 1, LinkOutcome::Erased, LossReason::IpgGap, 2, 20.0, 500, 0},
  };
  const PlatoonMetrics m = compute_metrics(rows, links, setup);
  ASSERT_EQ(m.followers.size(), 2u);
  const FollowerMetrics& f1 = m.followers[0];
  EXPECT_EQ(f1.vehicle, 1u);
  EXPECT_DOUBLE_EQ(f1.mean_abs_spacing_error_m, 1.0);  // |20-9-10|, |21-12-10|
  EXPECT_DOUBLE_EQ(f1.max_abs_spacing_error_m, 1.0);
  EXPECT_DOUBLE_EQ(f1.max_abs_accel_diff_to_leader_mps2, 1.0);  // |1 - 0|, |0.5 - 0.5|
  EXPECT_DOUBLE_EQ(f1.rms_jerk_mps3, 1.0);                      // (0.5 - 1) / 0.5
  EXPECT_TRUE(f1.without.empty()) << "radar only";
  const FollowerMetrics& f2 = m.followers[1];
  EXPECT_DOUBLE_EQ(f2.mean_abs_spacing_error_m, 2.0);  // |9-0-10|, |12+1-10|
  EXPECT_DOUBLE_EQ(f2.max_abs_spacing_error_m, 3.0);
  EXPECT_DOUBLE_EQ(f2.max_abs_accel_diff_to_leader_mps2, 1.0);
  EXPECT_DOUBLE_EQ(f2.rms_jerk_mps3, 3.0);  // (0.5 + 1) / 0.5
  ASSERT_EQ(f2.without.size(), 1u);
  EXPECT_EQ(f2.without[0].sender, 0u);
  EXPECT_DOUBLE_EQ(f2.without[0].share_of_steps, 0.5) << "drop: step 1 had no BSM of step 1";

  setup.controller.stale_policy = StalePolicy::Extrapolate;
  setup.controller.obsolete_after_s = 0.5;  // one step old is still usable
  EXPECT_DOUBLE_EQ(compute_metrics(rows, links, setup).followers[1].without[0].share_of_steps, 0.0);
  setup.controller.obsolete_after_s = 0.4;
  EXPECT_DOUBLE_EQ(compute_metrics(rows, links, setup).followers[1].without[0].share_of_steps, 0.5);
  // Without link rows the outages are not measured (and not claimed zero).
  const PlatoonMetrics states_only = compute_metrics(rows, 3, 10.0);
  EXPECT_FALSE(states_only.followers[1].outages_measured);
  EXPECT_TRUE(compute_metrics(rows, links, setup).followers[1].outages_measured);
}

// The streaming accumulator and the batch function agree bit for bit on a
// whole simulated run, with the outages of its own link rows.
TEST(Metrics, StreamedEqualsBatchOnARun) {
  Scenario s;
  s.vehicles = 4;
  s.step_s = 0.1;
  s.duration_s = 20.0;
  s.desired_gap_m = 20.0;
  s.seed = 3;
  s.leader = LeaderProfile::paper_default();
  s.controller.stale_policy = StalePolicy::Drop;
  s.channel = IidModel{0.4};
  s.initial_offset_m.assign(4, 0.0);
  const RunRecord run = simulate_in_process(s);
  const PlatoonMetrics batch = compute_metrics(run.states, run.links, s.metrics_setup());
  MetricsAccumulator streamed(s.metrics_setup());
  for (std::uint32_t k = 0; k < s.steps(); ++k) {
    std::vector<StateRow> states;
    std::vector<LinkRow> links;
    for (const StateRow& r : run.states)
      if (r.step == k) states.push_back(r);
    for (const LinkRow& r : run.links)
      if (r.step == k) links.push_back(r);
    streamed.add_links(links);
    streamed.add(states);
  }
  const PlatoonMetrics m = streamed.metrics();
  ASSERT_EQ(m.followers.size(), 3u);
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(m.followers[f].rms_jerk_mps3, batch.followers[f].rms_jerk_mps3);
    EXPECT_EQ(m.followers[f].mean_abs_spacing_error_m, batch.followers[f].mean_abs_spacing_error_m);
    ASSERT_EQ(m.followers[f].without.size(), f);  // APLF: vehicle f + 1 hears 0..f-1 by V2V
    for (std::size_t n = 0; n < m.followers[f].without.size(); ++n)
      EXPECT_EQ(m.followers[f].without[n].share_of_steps,
                batch.followers[f].without[n].share_of_steps);
  }
  // i.i.d. loss 0.4 under the drop policy: the share is the loss rate.
  // 200 steps per link: 3 sigma = 3 sqrt(0.24 / 200) = 0.104.
  for (const FollowerMetrics& f : m.followers)
    for (const NeighbourOutage& n : f.without) EXPECT_NEAR(n.share_of_steps, 0.4, 0.104);
}

// Rows of links that are not comm links (the radar pair, a receiver ahead, a
// vehicle the run does not have) do not count as BSMs heard.
TEST(Metrics, RowsOfOtherLinksAreIgnored) {
  const std::vector<StateRow> rows = {
      {0, 0, 20.0, 10.0, 0.0, 0.0}, {0, 1, 10.0, 10.0, 0.0, 0.0}, {0, 2, 0.0, 10.0, 0.0, 0.0}};
  MetricsSetup setup{3, 10.0, 0.1, ControllerParams{}};
  setup.controller.topology = Topology::APLF;  // comm link 0 -> 2 only
  const std::vector<LinkRow> links = {
      {0, 1, 2, 0, LinkOutcome::Delivered, LossReason::None, 0, 10.0, 100, 0},
      {0, 2, 0, 0, LinkOutcome::Delivered, LossReason::None, 0, 20.0, 100, 0},
      {0, 7, 2, 0, LinkOutcome::Delivered, LossReason::None, 0, 70.0, 100, 0},
      {0, 0, 9, 0, LinkOutcome::Delivered, LossReason::None, 0, 90.0, 100, 0},
  };
  const PlatoonMetrics m = compute_metrics(rows, links, setup);
  ASSERT_EQ(m.followers[1].without.size(), 1u);
  EXPECT_EQ(m.followers[1].without[0].sender, 0u);
  EXPECT_DOUBLE_EQ(m.followers[1].without[0].share_of_steps, 1.0) << "0 -> 2 was never heard";
}

TEST(Metrics, IncompleteInputRejected) {
  const std::vector<StateRow> rows = {{0, 0, 0, 0, 0, 0}, {0, 1, 0, 0, 0, 0}, {1, 0, 0, 0, 0, 0}};
  EXPECT_THROW(compute_metrics(rows, 2, 10.0), std::invalid_argument);  // vehicle 1 at step 1
  EXPECT_THROW(compute_metrics(rows, 1, 10.0), std::invalid_argument);  // vehicle 1 >= 1
  const std::vector<StateRow> twice = {{0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0}};
  EXPECT_THROW(compute_metrics(twice, 1, 10.0), std::invalid_argument);
  const PlatoonMetrics none = compute_metrics({}, 3, 10.0);
  EXPECT_EQ(none.mean_abs_spacing_error_m, 0.0);
  EXPECT_EQ(none.mean_speed_diff_mps, 0.0);
}

}  // namespace
}  // namespace platoon::core
