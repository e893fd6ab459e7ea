#pragma once
// A reader for the subset of the DBC format that platoon.dbc uses (BO_ and
// SG_ lines, plain signals, no multiplexing), so that tests can hold the
// codec's tables against the contract file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace platoon::can {

struct DbcSignal {
  std::string name;
  unsigned start_bit = 0;
  unsigned length = 0;
  bool little_endian = true;  // @1 Intel, @0 Motorola
  bool is_signed = false;     // '-' signed, '+' unsigned
  double factor = 1.0;
  double offset = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::string unit;
  std::string receivers;
};

struct DbcMessage {
  std::uint32_t id = 0;
  std::string name;
  unsigned dlc = 0;
  std::string sender;
  std::vector<DbcSignal> signals;
  const DbcSignal* find(std::string_view signal) const;
};

struct Dbc {
  std::vector<DbcMessage> messages;
  const DbcMessage* find(std::uint32_t id) const;
};

// Throws std::runtime_error("line N: ...") on a BO_/SG_ line it cannot read.
Dbc parse_dbc(std::string_view text);
Dbc load_dbc(const std::filesystem::path& file);

}  // namespace platoon::can
