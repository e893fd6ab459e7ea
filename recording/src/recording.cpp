#include "platoon/recording/recording.hpp"

#include <fmt/format.h>

#include <iostream>

#include "platoon/process/exit_code.hpp"
#include "platoon/process/stop_signal.hpp"
#include "platoon/recording/summary.hpp"

namespace platoon::recording {

namespace {

double seconds(Recording::SteadyClock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

// Hands every sample to the assembler (and to the other sink, if any).
class Recording::Sink final : public RecorderSink {
 public:
  Sink(Recording& recording, RecorderSink* also) : recording_(recording), also_(also) {}

  void on_state(const core::StateRow& row, bool own_clock) override {
    recording_.assembler_.add_state(row);
    if (also_) also_->on_state(row, own_clock);
  }
  void on_batch(std::uint32_t step, std::span<const core::LinkRow> rows,
                std::span<const platoon_wire_SenderStatus> senders) override {
    recording_.assembler_.add_batch(step, {rows.begin(), rows.end()}, senders);
    if (also_) also_->on_batch(step, rows, senders);
  }
  void on_status(const platoon_wire_RunStatus& status) override {
    if (also_) also_->on_status(status);
  }
  void on_switch(const ProfileSwitch& answer) override {
    if (also_) also_->on_switch(answer);
  }

 private:
  Recording& recording_;
  RecorderSink* also_;
};

Recording::Recording(const core::Scenario& scenario, const std::filesystem::path& out_dir,
                     Recorder& recorder, RecorderSink* also)
    : scenario_(scenario),
      recorder_(recorder),
      files_(out_dir, scenario),
      assembler_(scenario.vehicles, scenario.steps()),
      sink_(std::make_unique<Sink>(*this, also)),
      wall_start_(SteadyClock::now()),
      next_checkpoint_(wall_start_ + std::chrono::seconds(1)) {}

Recording::~Recording() = default;

std::size_t Recording::poll(std::chrono::milliseconds timeout) {
  const std::size_t taken = recorder_.poll(timeout, *sink_);
  const auto now = SteadyClock::now();
  if (taken > 0 && !first_sample_) first_sample_ = now;
  assembler_.release([&](const ReleasedStep& s) { files_.add_step(s.states, s.links); }, false);
  if (!last_step_ && assembler_.decided() == scenario_.steps()) {
    last_step_ = now;
    recorder_.wake_on_states();  // the last step's states come with no batch after them
  }
  if (now >= next_checkpoint_) {
    checkpoint();
    next_checkpoint_ = now + std::chrono::seconds(1);
  }
  return taken;
}

bool Recording::run_finished() const {
  return recorder_.status() && recorder_.status()->phase == platoon_wire_PHASE_FINISHED &&
         assembler_.decided() == scenario_.steps();
}

RunTiming Recording::timing() const {
  RunTiming t;
  const auto now = SteadyClock::now();
  t.wall_seconds = seconds(now - wall_start_);
  if (first_sample_) {
    t.startup_seconds = seconds(*first_sample_ - wall_start_);
    t.stepping_seconds = seconds(last_step_.value_or(now) - *first_sample_);
  }
  return t;
}

// The files so far, and a summary that says how far they go.
void Recording::checkpoint() {
  files_.flush();
  RecordingState state{false, "recording", assembler_.missing()};
  write_summary(files_.dir(),
                make_summary(scenario_, files_, timing(), recorder_.profile_switches(),
                             recorder_.faults(), state));
}

std::optional<std::string> Recording::incomplete_because() const {
  const std::uint32_t steps = scenario_.steps();
  if (!recorder_.status() || recorder_.status()->phase != platoon_wire_PHASE_FINISHED)
    return std::string("the emulator never said it finished");
  if (files_.steps() < steps)
    return fmt::format("recorded {} of {} steps (no link events from step {} on)", files_.steps(),
                       steps, files_.steps());
  if (assembler_.missing().lost > 0)
    return fmt::format(
        "{} vehicle states were published (the emulator heard the next Bsm) "
        "but never arrived",
        assembler_.missing().lost);
  // The emulator's counters are a cross-check of the batches; a resumed
  // emulator counts its own steps only (and may decide its first step
  // again), so there the check is that every step has its one batch, which
  // the steps recorded above already say.
  const platoon_wire_RunStatus& st = *recorder_.status();
  const LinkAccounting& a = files_.accounting();
  if (st.first_step == 0 && (st.tx != a.tx || st.unmodeled != a.unmodeled || st.absent != a.absent))
    return fmt::format(
        "the emulator's final accounting (tx {} unmodeled {} absent {}) does not match the "
        "recorded link events (tx {} unmodeled {} absent {})",
        st.tx, st.unmodeled, st.absent, a.tx, a.unmodeled, a.absent);
  return std::nullopt;
}

int Recording::finish(const std::string& ended, std::chrono::milliseconds drain) {
  // Every writer waits for acknowledgements before exiting, so what is still
  // missing after a moment is really missing.
  const auto drain_deadline = SteadyClock::now() + drain;
  while (assembler_.released() < scenario_.steps() && SteadyClock::now() < drain_deadline) {
    poll(std::chrono::milliseconds(20));
  }
  if (!last_step_) last_step_ = SteadyClock::now();
  std::vector<std::pair<unsigned, std::uint32_t>> waiting = assembler_.waiting_for(5);
  assembler_.release([&](const ReleasedStep& s) { files_.add_step(s.states, s.links); }, true);
  const std::optional<std::string> problem = incomplete_because();
  const RecordingState state{!problem, ended, assembler_.missing()};
  files_.flush();
  const nlohmann::ordered_json summary = make_summary(
      scenario_, files_, timing(), recorder_.profile_switches(), recorder_.faults(), state);
  write_summary(files_.dir(), summary);
  std::cout << human_summary(summary) << "\n  results in " << files_.dir().string() << "\n";
  if (!problem) return process::exit_code(process::ExitCode::Ok);
  std::cerr << "platoon: run failed: " << *problem << " (" << ended << ")\n";
  if (!waiting.empty()) {
    std::string text;
    for (const auto& [vehicle, step] : waiting)
      text += fmt::format("{}vehicle {} step {}", text.empty() ? "" : ", ", vehicle, step);
    std::cerr << "  no state from: " << text << "\n";
  }
  std::cerr << "  the files hold the " << files_.steps() << " steps recorded; summary.json says "
            << "what is missing\n";
  return process::exit_code(process::ExitCode::Failed);
}

int record_platoon(const RecordOptions& options) {
  core::Scenario scenario = core::load_scenario(options.scenario_file);
  if (options.seed) scenario.seed = *options.seed;
  if (options.clock) scenario.clock = *options.clock;
  Recorder recorder(options.dds.domain_id, dds::dds_config(options.dds, "recorder"), &scenario);
  Recording recording(scenario, options.out_dir, recorder);
  std::cerr << fmt::format("[platoon record] {}: waiting for {} vehicles on DDS domain {}\n",
                           scenario.name, scenario.vehicles, options.dds.domain_id);
  const auto deadline = Recording::SteadyClock::now() + std::chrono::seconds(options.timeout_s);
  while (!recording.run_finished()) {
    if (int sig = process::stop_signal()) {
      recording.finish(fmt::format("stopped by signal {}", sig), std::chrono::milliseconds(0));
      return process::exit_code_for_signal(sig);
    }
    if (Recording::SteadyClock::now() > deadline) {
      std::cerr << fmt::format("platoon record: the run did not finish within {} s\n",
                               options.timeout_s);
      recording.finish(fmt::format("timed out after {} s", options.timeout_s));
      return process::exit_code(process::ExitCode::Failed);
    }
    recording.poll(std::chrono::milliseconds(100));
  }
  return recording.finish("finished");
}

}  // namespace platoon::recording
