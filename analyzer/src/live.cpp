#include "platoon/analyzer/live.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>

#include "core_input.hpp"
#include "platoon/analyzer/case_file.hpp"
#include "platoon/core/scenario.hpp"
#include "platoon/dds/stop_signal.hpp"
#include "platoon/launcher/recorder.hpp"
#include "platoon/launcher/recording.hpp"

namespace platoon::analyzer {

using SteadyClock = std::chrono::steady_clock;

void LiveView::add_states(const std::vector<core::StateRow>& rows, std::size_t from) {
  for (std::size_t i = from; i < rows.size(); ++i) {
    vehicles_ = std::max(vehicles_, rows[i].vehicle + 1);
    pending_[rows[i].step].push_back(rows[i]);
  }
  // The newest step every vehicle has reported; older partial steps are
  // dropped (an absent vehicle must not freeze the screen).
  for (auto it = pending_.rbegin(); it != pending_.rend(); ++it) {
    if (it->second.size() < vehicles_) continue;
    latest_ = it->second;
    std::sort(latest_.begin(), latest_.end(),
              [](const auto& a, const auto& b) { return a.vehicle < b.vehicle; });
    pending_.erase(pending_.begin(), it.base());
    break;
  }
}

void LiveView::add_links(const std::vector<core::LinkRow>& rows, std::size_t from) {
  for (std::size_t i = from; i < rows.size(); ++i) {
    const core::LinkRow& r = rows[i];
    LinkStats& s = links_[{r.sender, r.receiver}];
    ++s.tx;
    s.distance_m = r.distance_m;
    if (r.outcome == core::LinkOutcome::Delivered) {
      ++s.delivered;
      if (s.last_delivery) {
        const std::uint32_t gap = r.step - *s.last_delivery;
        ++s.gaps[std::min<std::uint32_t>(gap, 11) - 1];
      }
      s.last_delivery = r.step;
    } else if (r.outcome != core::LinkOutcome::Erased) {
      ++s.unmodeled;
      s.last_delivery.reset();  // the gap around it is unknown
    }
  }
}

std::string LiveView::render(const std::string& status_line) const {
  std::string out = status_line + "\n\n";
  out += gap_ ? fmt::format("{:>7} {:>6} {:>12} {:>9} {:>9} {:>9}\n", "vehicle", "step", "x (m)",
                            "v (m/s)", "a (m/s2)", "e (m)")
              : fmt::format("{:>7} {:>6} {:>12} {:>9} {:>9} {:>9}\n", "vehicle", "step", "x (m)",
                            "v (m/s)", "a (m/s2)", "gap (m)");
  for (std::size_t i = 0; i < latest_.size(); ++i) {
    const core::StateRow& r = latest_[i];
    std::string spacing = "-";
    if (i > 0) {
      const double d = latest_[i - 1].x_m - r.x_m;
      spacing = fmt::format("{:.3f}", gap_ ? d - *gap_ : d);
    }
    out += fmt::format("{:>7} {:>6} {:>12.2f} {:>9.3f} {:>9.3f} {:>9}\n", r.vehicle, r.step, r.x_m,
                       r.v_mps, r.a_mps2, spacing);
  }
  out += fmt::format("\n{:>6} {:>8} {:>6} {:>7} {:>9}  IPG histogram, 100..1000 ms, >1000 ms\n",
                     "link", "dist (m)", "tx", "PDR", "unmodeled");
  for (const auto& [id, s] : links_) {
    std::string histogram;
    for (const std::uint64_t n : s.gaps) histogram += fmt::format(" {:>5}", n);
    out +=
        fmt::format("{:>6} {:>8.1f} {:>6} {:>7.3f} {:>9} {}\n",
                    fmt::format("{}->{}", id.first, id.second), s.distance_m, s.tx,
                    s.tx > 0 ? static_cast<double>(s.delivered) / static_cast<double>(s.tx) : 0.0,
                    s.unmodeled, histogram);
  }
  return out;
}

namespace {

std::string phase_name(const std::optional<platoon_wire_RunStatus>& status) {
  if (!status) return "waiting for the emulator";
  switch (status->phase) {
    case platoon_wire_PHASE_RUNNING:
      return "running";
    case platoon_wire_PHASE_FINISHED:
      return "finished";
    case platoon_wire_PHASE_ABORTED:
      return "aborted";
    default:
      return "starting";
  }
}

}  // namespace

int run_live(const LiveOptions& o) {
  std::optional<core::Scenario> scenario;
  if (o.scenario) {
    scenario = core_input([&] { return core::load_scenario(*o.scenario); });
  }
  launcher::Recorder recorder(o.domain_id, o.dds_config_xml);
  LiveView view(scenario ? std::optional<double>(scenario->desired_gap_m) : std::nullopt);
  const auto start = SteadyClock::now();
  auto next_frame = start;
  std::size_t states_seen = 0, links_seen = 0;
  launcher::StepClock steps;
  const std::size_t expected_states = scenario ? launcher::expected_records(*scenario).states : 0;
  const auto frame = [&] {
    view.add_states(recorder.states(), states_seen);
    view.add_links(recorder.links(), links_seen);
    states_seen = recorder.states().size();
    links_seen = recorder.links().size();
    const auto& st = recorder.status();
    const std::string status = fmt::format(
        "domain {} | {} | step {} | tx {} delivered {} erased {} unmodeled {} | "
        "{} states, {} link events",
        o.domain_id, phase_name(st), st ? st->step : 0, st ? st->tx : 0, st ? st->delivered : 0,
        st ? st->erased : 0, st ? st->unmodeled : 0, states_seen, links_seen);
    std::cout << (o.clear_screen ? "\x1b[H\x1b[2J" : "----\n") << view.render(status) << std::flush;
  };
  bool ended = false;
  while (!ended) {
    recorder.poll(std::chrono::milliseconds(50));
    steps.note(recorder, expected_states);
    const auto& st = recorder.status();
    ended =
        st && (st->phase == platoon_wire_PHASE_FINISHED || st->phase == platoon_wire_PHASE_ABORTED);
    if (dds::stop_signal() != 0) break;
    if (o.timeout && SteadyClock::now() - start > *o.timeout) {
      std::cerr << "analyzer live: no end of run within " << o.timeout->count() << " s\n";
      break;
    }
    if (SteadyClock::now() >= next_frame && !ended) {
      frame();
      next_frame += o.interval;
    }
  }
  // The last samples can trail the final status by a few milliseconds.
  for (int i = 0; ended && i < 10 && recorder.poll(std::chrono::milliseconds(50)) > 0; ++i)
    steps.note(recorder, expected_states);
  frame();
  if (!o.record_dir) return 0;
  if (scenario && ended)
    return launcher::finish_recording(recorder, *scenario, *o.record_dir, start, steps);
  // No scenario (or no end): what was seen, as it was seen.
  std::filesystem::create_directories(*o.record_dir);
  core::write_states_csv(*o.record_dir / "states.csv", recorder.take_states());
  core::write_links_csv(*o.record_dir / "links.csv", recorder.take_links());
  std::cerr << "analyzer live: recorded what was seen in " << o.record_dir->string()
            << (ended ? "" : " (the run did not finish)") << "\n";
  return ended ? 0 : 1;
}

}  // namespace platoon::analyzer
