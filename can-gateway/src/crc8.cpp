#include "platoon/can/crc8.hpp"

#include <array>

namespace platoon::can {
namespace {

constexpr std::array<std::uint8_t, 256> make_table() {
  std::array<std::uint8_t, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned r = i;
    for (int bit = 0; bit < 8; ++bit) r = (r & 0x80u) ? ((r << 1) ^ 0x1Du) : (r << 1);
    table[i] = static_cast<std::uint8_t>(r & 0xFFu);
  }
  return table;
}
constexpr std::array<std::uint8_t, 256> kTable = make_table();

}  // namespace

std::uint8_t crc8_update(std::uint8_t crc, std::span<const std::uint8_t> data) {
  for (std::uint8_t byte : data) crc = kTable[static_cast<std::uint8_t>(crc ^ byte)];
  return crc;
}

std::uint8_t crc8_sae_j1850(std::span<const std::uint8_t> data) {
  return crc8_finish(crc8_update(0xFF, data));
}

}  // namespace platoon::can
