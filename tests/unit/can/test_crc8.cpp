// CRC-8 SAE J1850 against the published vectors: the catalogue check value
// ("123456789" -> 0x4B, reveng CRC-8/SAE-J1850) and the seven vectors of the
// AUTOSAR "Specification of CRC Routines" (8-bit SAE J1850 table).
#include <gtest/gtest.h>

#include <string_view>
#include <vector>

#include "platoon/can/crc8.hpp"

using platoon::can::crc8_sae_j1850;

TEST(Crc8, CatalogueCheckValue) {
  constexpr std::string_view text = "123456789";
  std::vector<std::uint8_t> bytes(text.begin(), text.end());
  EXPECT_EQ(crc8_sae_j1850(bytes), 0x4B);
}

struct Vector {
  std::vector<std::uint8_t> data;
  std::uint8_t crc;
};

TEST(Crc8, AutosarVectors) {
  const std::vector<Vector> vectors = {
      {{0x00, 0x00, 0x00, 0x00}, 0x59},
      {{0xF2, 0x01, 0x83}, 0x37},
      {{0x0F, 0xAA, 0x00, 0x55}, 0x79},
      {{0x00, 0xFF, 0x55, 0x11}, 0xB8},
      {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 0xCB},
      {{0x92, 0x6B, 0x55}, 0x8C},
      {{0xFF, 0xFF, 0xFF, 0xFF}, 0x74},
  };
  for (const Vector& v : vectors) EXPECT_EQ(crc8_sae_j1850(v.data), v.crc);
}

TEST(Crc8, IncrementalEqualsOneShot) {
  const std::vector<std::uint8_t> all = {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
  const std::span<const std::uint8_t> s(all);
  std::uint8_t crc = platoon::can::crc8_update(0xFF, s.first(4));
  crc = platoon::can::crc8_update(crc, s.subspan(4));
  EXPECT_EQ(platoon::can::crc8_finish(crc), 0xCB);
}

TEST(Crc8, DetectsEverySingleBitFlip) {
  std::vector<std::uint8_t> data = {0x12, 0x34, 0x56, 0x78, 0x9A, 0xBC, 0xDE};
  const std::uint8_t good = crc8_sae_j1850(data);
  for (std::size_t byte = 0; byte < data.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      data[byte] = static_cast<std::uint8_t>(data[byte] ^ (1u << bit));
      EXPECT_NE(crc8_sae_j1850(data), good) << byte << ":" << bit;
      data[byte] = static_cast<std::uint8_t>(data[byte] ^ (1u << bit));
    }
  }
}
