#include "platoon/dds/participant.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "platoon/dds/error.hpp"

namespace platoon::dds {

std::string loopback_config_xml(unsigned max_participants) {
  // Unicast only, on the loopback interface: no traffic ever leaves the host
  // and no multicast on any interface.
  return fmt::format(
      "<CycloneDDS><Domain Id=\"any\">"
      "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast></General>"
      "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<MaxAutoParticipantIndex>{}</MaxAutoParticipantIndex>"
      "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
      // Readers acknowledge only when asked by a heartbeat; the default base
      // interval (100 ms) makes every writer's final wait_for_acks cost up to
      // 100 ms. On loopback a 10 ms base is cheap.
      "<Internal><HeartbeatInterval min=\"1ms\" minsched=\"2ms\">10ms</HeartbeatInterval>"
      "</Internal>"
      "</Domain></CycloneDDS>",
      max_participants);
}

std::string read_config_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in)
    throw std::runtime_error(fmt::format("{}: cannot open DDS configuration", file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Participant::Participant(dds_domainid_t domain_id, const std::string& config_xml)
    : domain_id_(domain_id) {
  const dds_entity_t domain = dds_create_domain(domain_id, config_xml.c_str());
  if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
    // The domain already exists in this process (another participant made it).
  } else {
    domain_ = Entity(check(domain, fmt::format("dds_create_domain {}", domain_id)));
  }
  participant_ = Entity(check(dds_create_participant(domain_id, nullptr, nullptr),
                              fmt::format("dds_create_participant on domain {}", domain_id)));
}

}  // namespace platoon::dds
