#pragma once
// The project's topics: names, C types from idl/platoon.idl and their QoS.
#include <string>

#include "platoon.h"
#include "platoon/dds/typed.hpp"

namespace platoon::dds {

template <>
struct TopicTraits<platoon_wire_Bsm> {
  static const dds_topic_descriptor_t& descriptor() { return platoon_wire_Bsm_desc; }
};
template <>
struct TopicTraits<platoon_wire_RxFrame> {
  static const dds_topic_descriptor_t& descriptor() { return platoon_wire_RxFrame_desc; }
};
template <>
struct TopicTraits<platoon_wire_VehicleState> {
  static const dds_topic_descriptor_t& descriptor() { return platoon_wire_VehicleState_desc; }
};
template <>
struct TopicTraits<platoon_wire_AccelCommand> {
  static const dds_topic_descriptor_t& descriptor() { return platoon_wire_AccelCommand_desc; }
};
template <>
struct TopicTraits<platoon_wire_RunStatus> {
  static const dds_topic_descriptor_t& descriptor() { return platoon_wire_RunStatus_desc; }
};

template <>
struct TopicTraits<platoon_wire_LinkEventBatch> {
  static const dds_topic_descriptor_t& descriptor() { return platoon_wire_LinkEventBatch_desc; }
};
template <>
struct TopicTraits<platoon_wire_VehicleFeedback> {
  static const dds_topic_descriptor_t& descriptor() { return platoon_wire_VehicleFeedback_desc; }
};

template <>
struct TopicTraits<platoon_wire_ProfileCommand> {
  static const dds_topic_descriptor_t& descriptor() { return platoon_wire_ProfileCommand_desc; }
};
template <>
struct TopicTraits<platoon_wire_ProfileAck> {
  static const dds_topic_descriptor_t& descriptor() { return platoon_wire_ProfileAck_desc; }
};
template <>
struct TopicTraits<platoon_wire_RecorderMatches> {
  static const dds_topic_descriptor_t& descriptor() { return platoon_wire_RecorderMatches_desc; }
};

namespace topic {
inline constexpr const char* kBsm = "platoon/Bsm";
// One RxFrame topic per receiver, so an agent is sent only its own frames.
inline std::string rx_frame_for(unsigned receiver) {
  return "platoon/RxFrame/" + std::to_string(receiver);
}
inline constexpr const char* kVehicleState = "platoon/VehicleState";
inline constexpr const char* kAccelCommand = "platoon/AccelCommand";
inline constexpr const char* kVehicleFeedback = "platoon/VehicleFeedback";
inline constexpr const char* kLinkEvents = "platoon/LinkEvents";
inline constexpr const char* kRunStatus = "platoon/RunStatus";
// Operator -> emulator: loss profiles injected at runtime.
inline constexpr const char* kProfileCommand = "platoon/ProfileCommand";
// Emulator -> operator: accepted / rejected.
inline constexpr const char* kProfileAck = "platoon/ProfileAck";
// The run's recorder republishes every accepted command here (transient
// local), so an emulator that restarts mid-run gets them back.
inline constexpr const char* kRetainedProfileCommand = "platoon/RetainedProfileCommand";
// Recorder -> writers of recorded streams: whom its readers have matched.
inline constexpr const char* kRecorderMatches = "platoon/RecorderMatches";
}  // namespace topic

// The command id of the sample a recorder writes on the retained topic after
// its retained commands (at start, and after each new one). The topic keeps
// the last sample of each instance (Qos::latest_state), so a writer's history
// is each command once and then the newest marker, delivered in the order
// written: a resuming emulator that has the marker of every recorder has all
// their commands.
inline constexpr const char* kEndOfRetainedCommands = "~end-of-retained-commands";

}  // namespace platoon::dds
