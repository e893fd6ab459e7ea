#pragma once
// A domain created with an explicit Cyclone configuration (never the default
// network interface), and a participant on it.
#include <filesystem>
#include <string>

#include "platoon/dds/entity.hpp"

namespace platoon::dds {

// Loopback-only unicast configuration: interface 127.0.0.1, no multicast,
// peer 127.0.0.1, participant indices up to `max_participants` (Cyclone probes
// every index, so this must exceed the number of processes on the host).
std::string loopback_config_xml(unsigned max_participants = 60);

// Reads a Cyclone XML configuration file; throws std::runtime_error naming it.
std::string read_config_file(const std::filesystem::path& file);

class Participant {
 public:
  // Creates domain `domain_id` in this process with `config_xml` (one domain
  // per process: a second Participant on the same id reuses it), then a
  // participant on it.
  Participant(dds_domainid_t domain_id, const std::string& config_xml);

  dds_entity_t get() const { return participant_.get(); }
  dds_domainid_t domain_id() const { return domain_id_; }

 private:
  dds_domainid_t domain_id_;
  Entity domain_;       // 0 when the domain already existed in this process
  Entity participant_;  // deleted before domain_ (declared after it)
};

}  // namespace platoon::dds
