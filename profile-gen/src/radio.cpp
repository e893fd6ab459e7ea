#include "platoon/sidelink/radio.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace platoon::sidelink {
namespace {

constexpr double kSpeedOfLight = 3e8;  // m/s, as in the WINNER+ formulas
constexpr double kThermalNoiseDbmPerHz = -174.0;
constexpr double kMinDistanceM = 3.0;  // WINNER+ B1 validity floor
constexpr double kStepS = 0.1;         // shadowing is stepped every 100 ms

}  // namespace

LinkBudget link_budget(const Parameters& p) {
  LinkBudget b;
  b.data_rbs = kChannelRbs / p.subchannels - kSciRbs;
  if (b.data_rbs < 1)
    throw ParameterError("--subchannels",
                         fmt::format("{} subchannels of a {}-RB channel leave no RB for data after "
                                     "the {}-RB SCI",
                                     p.subchannels, kChannelRbs, kSciRbs));
  const double bits = 8.0 * p.bytes + kCrcBits;
  const double resource_elements =
      static_cast<double>(b.data_rbs * kSubcarriersPerRb * kDataSymbolsPerSubframe);
  b.bits_per_re = bits / resource_elements;
  if (b.bits_per_re > kMaxBitsPerResourceElement)
    throw ParameterError(
        "--bytes",
        fmt::format("{} bytes need {:.2f} bits per resource element in one of {} "
                    "subchannels ({} data RBs); at most {} fit (16QAM)",
                    p.bytes, b.bits_per_re, p.subchannels, b.data_rbs, kMaxBitsPerResourceElement));
  b.sinr_threshold_db = p.shannon_gap_db + 10.0 * std::log10(std::exp2(b.bits_per_re) - 1.0);
  b.noise_dbm = kThermalNoiseDbmPerHz + 10.0 * std::log10(kBandwidthHz) + p.noise_figure_db +
                10.0 * std::log10(static_cast<double>(b.data_rbs) / kChannelRbs);
  b.sensitivity_dbm = p.sensitivity_dbm;
  b.exclusion_threshold_dbm =
      p.rsrp_threshold_dbm + 10.0 * std::log10(static_cast<double>(b.data_rbs * kSubcarriersPerRb));
  return b;
}

double path_loss_db(double distance_m, const Parameters& p) {
  const double d = std::max(distance_m, kMinDistanceM);
  const double fc_ghz = p.carrier_ghz;
  const double h = p.antenna_height_m;  // both ends; environment height 0
  const double breakpoint_m = 4.0 * h * h * fc_ghz * 1e9 / kSpeedOfLight;
  const double winner =
      d < breakpoint_m
          ? 22.7 * std::log10(d) + 27.0 + 20.0 * std::log10(fc_ghz)
          : 40.0 * std::log10(d) + 7.56 - 2.0 * 17.3 * std::log10(h) + 2.7 * std::log10(fc_ghz);
  const double free_space = 20.0 * std::log10(d) + 46.4 + 20.0 * std::log10(fc_ghz / 5.0);
  return std::max(winner, free_space);
}

double shadowing_step_correlation(const Parameters& p) {
  return std::exp(-p.speed_mps * kStepS / p.decorrelation_m);
}

}  // namespace platoon::sidelink
