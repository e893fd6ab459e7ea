#pragma once
// The one mapping between the wire types (idl/platoon.idl) and the core types.
#include <vector>

#include "platoon.h"
#include "platoon/core/records.hpp"
#include "platoon/core/sample_checks.hpp"
#include "platoon/core/vehicle_logic.hpp"

namespace platoon::dds {

platoon_wire_Bsm to_wire(const core::BsmInfo& bsm, double step_s, unsigned itt_ms = 100);
core::BsmInfo from_wire(const platoon_wire_Bsm& bsm);
core::BsmInfo from_wire(const platoon_wire_DeliveredBsm& bsm);

// The returned frame points into `storage`, which must outlive it.
platoon_wire_RxFrame to_wire(unsigned receiver, const core::RxContent& content, double step_s,
                             std::vector<platoon_wire_DeliveredBsm>& storage);
core::RxContent from_wire(const platoon_wire_RxFrame& frame);

platoon_wire_LinkEvent to_wire(const core::LinkRow& row);
core::LinkRow from_wire(const platoon_wire_LinkEvent& event);

// A ProfileCommand's target; the command's payload and format are read as
// they are (see core::parse_channel_update).
core::ProfileTarget target_of(const platoon_wire_ProfileCommand& command);
// Fills scope and ids of `command` from `target`.
void set_target(platoon_wire_ProfileCommand& command, const core::ProfileTarget& target);

platoon_wire_VehicleState to_wire(const core::StateRow& row);
core::StateRow from_wire(const platoon_wire_VehicleState& state);

platoon_wire_Rejections to_wire(const core::RejectionCounters& counters);
core::RejectionCounters from_wire(const platoon_wire_Rejections& rejections);

}  // namespace platoon::dds
