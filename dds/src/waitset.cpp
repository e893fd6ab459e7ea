#include "platoon/dds/typed.hpp"

namespace platoon::dds {

WaitSet::WaitSet(const Participant& participant)
    : waitset_(check(dds_create_waitset(participant.get()), "dds_create_waitset")) {}

void WaitSet::attach_reader(dds_entity_t reader) {
  Entity condition(
      check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition"));
  check(dds_waitset_attach(waitset_.get(), condition.get(), condition.get()), "dds_waitset_attach");
  conditions_.push_back(std::move(condition));
}

dds_return_t WaitSet::wait(std::chrono::nanoseconds timeout) {
  return dds_waitset_wait(waitset_.get(), nullptr, 0, timeout.count());
}

dds_return_t WaitSet::wait_until(dds_time_t deadline) {
  return dds_waitset_wait_until(waitset_.get(), nullptr, 0, deadline);
}

void WaitSet::trigger() {
  dds_waitset_set_trigger(waitset_.get(), true);
}

}  // namespace platoon::dds
