#include "platoon/recording/recorder.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "platoon/core/channel_world.hpp"
#include "platoon/dds/convert.hpp"
#include "platoon/dds/recorder_matches.hpp"
#include "platoon/dds/wire.hpp"

namespace platoon::recording {

namespace wire = platoon::dds;
namespace topics = platoon::dds::topics;

// A reader of a recorded stream as `role` reads it.
template <class Spec>
wire::TopicReader<Spec> recorded_stream(const wire::Participant& p, Recorder::Role role) {
  return role == Recorder::Role::Recorder ? wire::TopicReader<Spec>(p)
                                          : wire::TopicReader<Spec>(p, wire::as_observer);
}

struct Recorder::Dds {
  Dds(std::uint32_t domain_id, const std::string& xml, Role role)
      : participant(domain_id, xml),
        state_reader(recorded_stream<topics::VehicleState>(participant, role)),
        link_reader(recorded_stream<topics::LinkEvents>(participant, role)),
        status_reader(participant),
        command_reader(participant),
        ack_reader(participant),
        waitset(participant) {
    if (role == Role::Recorder) {
      retained_writer.emplace(participant);
      matches.emplace(participant,
                      std::vector<dds_entity_t>{state_reader.get(), link_reader.get()});
    }
    // States do not wake the recorder (until wake_on_states): N of them
    // arrive each step, each a wake-up of its own. The batches wake it: an
    // agent publishes its state of step k before its Bsm of step k + 1, so
    // the batch of step k + 1 finds them in. While an emulator is gone the
    // poll's timeout takes them.
    waitset.attach(link_reader);
    waitset.attach(status_reader);
    waitset.attach(command_reader);
    waitset.attach(ack_reader);
  }
  wire::Participant participant;
  wire::TopicReader<topics::VehicleState> state_reader;
  wire::TopicReader<topics::LinkEvents> link_reader;
  wire::TopicReader<topics::RunStatus> status_reader;
  wire::TopicReader<topics::ProfileCommand> command_reader;
  wire::TopicReader<topics::ProfileAck> ack_reader;
  std::optional<wire::TopicWriter<topics::RetainedProfileCommand>> retained_writer;  // Recorder
  std::optional<wire::RecorderMatchesPublisher> matches;                             // Recorder
  wire::WaitSet waitset;
};

namespace {

// A ProfileCommand whose strings and payload live in the copy itself.
struct OwnedCommand {
  explicit OwnedCommand(const platoon_wire_ProfileCommand& c)
      : wire_(c),
        id_(c.command_id != nullptr ? c.command_id : ""),
        payload_(c.payload._buffer, c.payload._buffer + c.payload._length) {}
  platoon_wire_ProfileCommand sample() {
    platoon_wire_ProfileCommand out = wire_;
    out.command_id = id_.data();
    out.payload._buffer = payload_.data();
    out.payload._length = out.payload._maximum = static_cast<uint32_t>(payload_.size());
    out.payload._release = false;
    return out;
  }

 private:
  platoon_wire_ProfileCommand wire_;
  std::string id_;
  std::vector<uint8_t> payload_;
};

// The comm links a batch of shard `shard` of `shards` holds: those of its
// receivers, a contiguous run of `links` (they are in receiver order).
std::span<const core::LinkId> links_of_shard(const std::vector<core::LinkId>& links,
                                             unsigned vehicles, unsigned shard, unsigned shards) {
  if (shards <= 1) return links;
  const core::ReceiverRange r = core::shard_receivers(vehicles, shard, shards);
  const auto begin = std::find_if(links.begin(), links.end(),
                                  [&](const core::LinkId& l) { return l.receiver >= r.begin; });
  const auto end =
      std::find_if(begin, links.end(), [&](const core::LinkId& l) { return l.receiver >= r.end; });
  return {begin, end};
}

// Why a LinkEventBatch cannot be this run's (nullopt: it can). `links`: the
// comm links it must hold (a shard's: links_of_shard); without the run's
// comm links only the events themselves are checked.
std::optional<core::Rejection> check_batch(const platoon_wire_LinkEventBatch& batch,
                                           std::optional<std::span<const core::LinkId>> links,
                                           unsigned vehicles, std::uint32_t steps) {
  if (links && batch.events._length != links->size()) return core::Rejection::Malformed;
  for (uint32_t i = 0; i < batch.events._length; ++i) {
    const platoon_wire_LinkEvent& e = batch.events._buffer[i];
    if (links && (e.sender != (*links)[i].sender || e.receiver != (*links)[i].receiver)) {
      return core::Rejection::UnknownId;
    }
    if (!std::isfinite(e.distance_m)) return core::Rejection::NonFinite;
    if (e.step != batch.step || e.seq != batch.step ||
        static_cast<int>(e.outcome) > static_cast<int>(platoon_wire_OUTCOME_ABSENT) ||
        static_cast<int>(e.reason) > static_cast<int>(platoon_wire_REASON_SENDER_ABSENT)) {
      return core::Rejection::Malformed;
    }
  }
  if (links && batch.senders._length != vehicles) return core::Rejection::Malformed;
  for (uint32_t i = 0; i < batch.senders._length; ++i) {
    if (static_cast<int>(batch.senders._buffer[i]) > static_cast<int>(platoon_wire_SENDER_ABSENT))
      return core::Rejection::Malformed;
  }
  if (batch.step >= steps) return core::Rejection::OutOfWindow;
  return std::nullopt;
}

}  // namespace

platoon_wire_RunStatus combined_status(const std::map<unsigned, platoon_wire_RunStatus>& shards) {
  platoon_wire_RunStatus out = shards.begin()->second;
  const unsigned count = std::max<unsigned>(out.shards, 1);
  if (count == 1 && shards.size() == 1) return out;
  out.shard = 0;
  out.tx = out.delivered = out.erased = out.unmodeled = out.absent = 0;
  unsigned finished = 0;
  bool aborted = false;
  for (const auto& [shard, s] : shards) {
    // Link counters are each shard's own receivers'; the per-sender ones
    // (deadline misses, absent steps, rejected Bsms) every shard counts for
    // every sender, so the first shard's stand for the run.
    out.tx += s.tx;
    out.delivered += s.delivered;
    out.erased += s.erased;
    out.unmodeled += s.unmodeled;
    out.absent += s.absent;
    out.step = std::min(out.step, s.step);
    out.first_step = std::max(out.first_step, s.first_step);
    finished += s.phase == platoon_wire_PHASE_FINISHED ? 1 : 0;
    aborted = aborted || s.phase == platoon_wire_PHASE_ABORTED;
  }
  out.phase = aborted                                       ? platoon_wire_PHASE_ABORTED
              : finished == count && shards.size() == count ? platoon_wire_PHASE_FINISHED
                                                            : platoon_wire_PHASE_RUNNING;
  return out;
}

// Commands and acks arrive on different topics, in either order.
struct Recorder::Commands {
  std::map<std::string, OwnedCommand> seen;  // by command id
  std::set<std::string> accepted;
  std::set<std::string> retained;
};

namespace {

void write_end_of_retained(wire::Writer<platoon_wire_ProfileCommand>& writer) {
  platoon_wire_ProfileCommand marker{};
  marker.command_id = const_cast<char*>(wire::kEndOfRetainedCommands);
  // A failed write is not retried here: the marker is written again after
  // every retained command, and a resuming emulator waits for it.
  if (const dds_return_t rc = writer.write(marker); rc < 0)
    spdlog::warn("recorder: could not write the end-of-retained marker: {}", dds_strretcode(rc));
}

}  // namespace

Recorder::Recorder(std::uint32_t domain_id, const std::string& dds_config_xml,
                   const core::Scenario* scenario, Role role)
    : dds_(std::make_unique<Dds>(domain_id, dds_config_xml, role)),
      commands_(std::make_unique<Commands>()),
      vehicles_(scenario ? scenario->vehicles : std::numeric_limits<unsigned>::max()),
      steps_(scenario ? scenario->steps() : std::numeric_limits<std::uint32_t>::max()),
      comm_links_(scenario ? scenario->links() : std::vector<core::LinkId>{}),
      check_links_(scenario != nullptr) {
  if (dds_->retained_writer) write_end_of_retained(*dds_->retained_writer);
}

Recorder::~Recorder() = default;

core::RejectionCounters Recorder::agents_rejected() const {
  core::RejectionCounters sum;
  for (const auto& [vehicle, c] : agents_rejected_) {
    sum.non_finite += c.non_finite;
    sum.unknown_id += c.unknown_id;
    sum.replayed += c.replayed;
    sum.out_of_window += c.out_of_window;
    sum.malformed += c.malformed;
  }
  return sum;
}

FaultCounters Recorder::faults() const {
  FaultCounters f;
  f.absent_steps = status_ ? status_->absent_steps : 0;
  f.own_clock_steps = own_clock_steps_;
  if (status_) f.emulator = wire::from_wire(status_->rejected);
  f.agents = agents_rejected();
  f.recorder = rejected_;
  return f;
}

std::size_t Recorder::poll(std::chrono::milliseconds timeout, RecorderSink& sink) {
  if (dds_->matches) dds_->matches->publish_if_changed();
  (void)dds_->waitset.wait(timeout);
  std::size_t taken = 0;
  take_states(sink, taken);
  take_batches(sink, taken);
  take_answers(sink, taken);
  retain_accepted();
  return taken;
}

void Recorder::wake_on_states() {
  if (states_wake_) return;
  dds_->waitset.attach(dds_->state_reader);
  states_wake_ = true;
}

void Recorder::take_states(RecorderSink& sink, std::size_t& taken) {
  (void)dds_->state_reader.take_each([&](const platoon_wire_VehicleState& s) {
    ++taken;
    const core::StateRow row = wire::from_wire(s);
    const auto last = last_state_step_.find(row.vehicle);
    if (const auto rejection = core::check_state(
            row, vehicles_,
            last == last_state_step_.end() ? std::nullopt
                                           : std::optional<std::uint32_t>(last->second))) {
      rejected_.count(*rejection);
      return;
    }
    if (row.step >= steps_) {
      rejected_.count(core::Rejection::OutOfWindow);
      return;
    }
    last_state_step_[row.vehicle] = row.step;
    if (s.own_clock) ++own_clock_steps_;
    // Counts only grow: the newest report of an agent is its total so far.
    core::RejectionCounters& agent = agents_rejected_[row.vehicle];
    const core::RejectionCounters reported = wire::from_wire(s.rejected);
    if (reported.total() >= agent.total()) agent = reported;
    sink.on_state(row, s.own_clock);
  });
}

void Recorder::take_batches(RecorderSink& sink, std::size_t& taken) {
  (void)dds_->link_reader.take_each([&](const platoon_wire_LinkEventBatch& batch) {
    ++taken;
    const unsigned shards = std::max<unsigned>(batch.shards, 1);
    if (shard_parts_.has(batch.step, batch.shard)) {
      ++repeated_link_batches_;
      rejected_.count(core::Rejection::Replayed);
      return;
    }
    std::optional<std::span<const core::LinkId>> links;
    if (check_links_ && batch.shard < shards && shards <= vehicles_)
      links = links_of_shard(comm_links_, vehicles_, batch.shard, shards);
    if (const auto rejection = check_batch(batch, links, vehicles_, steps_)) {
      rejected_.count(*rejection);
      return;
    }
    std::vector<core::LinkRow> rows;
    rows.reserve(batch.events._length);
    for (uint32_t i = 0; i < batch.events._length; ++i) {
      rows.push_back(wire::from_wire(batch.events._buffer[i]));
    }
    const auto rejection =
        shard_parts_.add(batch.step, batch.shard, shards, std::move(rows),
                         {batch.senders._buffer, batch.senders._buffer + batch.senders._length});
    if (rejection == core::Rejection::Replayed) ++repeated_link_batches_;
    if (rejection) rejected_.count(*rejection);
  });
  for (const WholeStep& step : shard_parts_.take_whole())
    sink.on_batch(step.step, step.rows, step.senders);
}

void Recorder::take_answers(RecorderSink& sink, std::size_t& taken) {
  (void)dds_->status_reader.take_each([&](const platoon_wire_RunStatus& s) {
    shard_status_[s.shard] = s;
    status_ = combined_status(shard_status_);
    ++taken;
    sink.on_status(*status_);
  });
  (void)dds_->command_reader.take_each([&](const platoon_wire_ProfileCommand& c) {
    commands_->seen.try_emplace(c.command_id != nullptr ? c.command_id : "", c);
    ++taken;
  });
  (void)dds_->ack_reader.take_each([&](const platoon_wire_ProfileAck& a) {
    ++taken;
    ProfileSwitch s{a.command_id != nullptr ? a.command_id : "",
                    a.accepted,
                    a.effective_step,
                    a.profile_id,
                    a.links,
                    a.reason != nullptr ? a.reason : ""};
    if (s.accepted) {
      commands_->accepted.insert(s.command_id);
      // The ack carries the command: retained even if the operator's sample
      // never reached this recorder.
      if (a.command.command_id != nullptr) commands_->seen.try_emplace(s.command_id, a.command);
    }
    // A restarted emulator acknowledges the restored commands again.
    const bool repeat = std::any_of(switches_.begin(), switches_.end(), [&](const auto& e) {
      return e.command_id == s.command_id && e.accepted == s.accepted;
    });
    if (repeat) return;
    switches_.push_back(s);
    sink.on_switch(s);
  });
}

void Recorder::retain_accepted() {
  if (!dds_->retained_writer) return;
  for (const std::string& id : commands_->accepted) {
    auto it = commands_->seen.find(id);
    if (it == commands_->seen.end() || commands_->retained.contains(id)) continue;
    if (const dds_return_t rc = dds_->retained_writer->write(it->second.sample()); rc < 0) {
      spdlog::warn("recorder: could not retain profile {} (retried): {}", id, dds_strretcode(rc));
      continue;
    }
    commands_->retained.insert(id);
    write_end_of_retained(*dds_->retained_writer);
  }
}

}  // namespace platoon::recording
