#include "platoon/launcher/recorder.hpp"

#include "platoon/dds/convert.hpp"
#include "platoon/dds/wire.hpp"

namespace platoon::launcher {

namespace wire = platoon::dds;

struct Recorder::Dds {
  Dds(std::uint32_t domain_id, const std::string& xml)
      : participant(domain_id, xml),
        state_topic(participant, wire::topic::kVehicleState),
        state_reader(participant, state_topic, wire::Qos::lossless()),
        link_topic(participant, wire::topic::kLinkEvents),
        link_reader(participant, link_topic, wire::Qos::lossless()),
        status_topic(participant, wire::topic::kRunStatus),
        status_reader(participant, status_topic, wire::Qos::latest_state()),
        waitset(participant) {
    waitset.attach(state_reader);
    waitset.attach(link_reader);
    waitset.attach(status_reader);
  }
  wire::Participant participant;
  wire::Topic<platoon_wire_VehicleState> state_topic;
  wire::Reader<platoon_wire_VehicleState> state_reader;
  wire::Topic<platoon_wire_LinkEventBatch> link_topic;
  wire::Reader<platoon_wire_LinkEventBatch> link_reader;
  wire::Topic<platoon_wire_RunStatus> status_topic;
  wire::Reader<platoon_wire_RunStatus> status_reader;
  wire::WaitSet waitset;
};

Recorder::Recorder(std::uint32_t domain_id, const std::string& dds_config_xml)
    : dds_(std::make_unique<Dds>(domain_id, dds_config_xml)) {}

Recorder::~Recorder() = default;

std::size_t Recorder::poll(std::chrono::milliseconds timeout) {
  dds_->waitset.wait(timeout);
  std::size_t taken = 0;
  dds_->state_reader.take_each([&](const platoon_wire_VehicleState& s) {
    states_.push_back(wire::from_wire(s));
    ++taken;
  });
  dds_->link_reader.take_each([&](const platoon_wire_LinkEventBatch& batch) {
    for (uint32_t i = 0; i < batch.events._length; ++i) {
      links_.push_back(wire::from_wire(batch.events._buffer[i]));
    }
    ++link_batches_;
    ++taken;
  });
  dds_->status_reader.take_each([&](const platoon_wire_RunStatus& s) {
    status_ = s;
    ++taken;
  });
  return taken;
}

}  // namespace platoon::launcher
