#pragma once
// Link budget of one BSM: path loss, noise, SINR threshold, thresholds in the
// power unit the simulation compares (received power over the packet's RBs).
#include <cmath>

#include "platoon/sidelink/parameters.hpp"

namespace platoon::sidelink {

// Fixed by the channel (LTE numerology, TS 36.211 / 36.213): 10 MHz, 50 RBs
// of 12 subcarriers, 14 SC-FDMA symbols per 1 ms subframe of which 4 carry
// PSSCH DMRS and the last is a guard, so 9 carry data; the SCI (PSCCH) takes
// 2 RBs of the packet's subchannel; the transport block carries a 24-bit CRC.
inline constexpr double kBandwidthHz = 10e6;
inline constexpr int kChannelRbs = 50;
inline constexpr int kSubcarriersPerRb = 12;
inline constexpr int kDataSymbolsPerSubframe = 9;
inline constexpr int kSciRbs = 2;
inline constexpr int kCrcBits = 24;
// 16QAM at the highest code rate of the LTE tables (~0.93): Rel-14 PSSCH.
inline constexpr double kMaxBitsPerResourceElement = 3.7;

struct LinkBudget {
  int data_rbs = 0;                      // RBs of the packet's data (PSSCH)
  double bits_per_re = 0.0;              // required spectral efficiency
  double sinr_threshold_db = 0.0;        // shannon_gap_db + 10 log10(2^bits_per_re - 1)
  double noise_dbm = 0.0;                // thermal noise + NF over data_rbs
  double sensitivity_dbm = 0.0;          // received power needed to detect packet and SCI
  double exclusion_threshold_dbm = 0.0;  // rsrp_threshold_dbm over the data REs
};

// Throws ParameterError naming --bytes / --subchannels when a BSM does not fit
// into one subchannel.
LinkBudget link_budget(const Parameters& p);

// WINNER+ B1 LOS (3GPP TR 36.885 highway LOS), never below free space; below
// 3 m the 3 m value. Mean path loss in dB at a distance in metres.
double path_loss_db(double distance_m, const Parameters& p);

// Correlation of the shadowing between two 100 ms steps:
// exp(-speed * 0.1 s / decorrelation) (Gudmundson's exponential model).
double shadowing_step_correlation(const Parameters& p);

inline double dbm_to_mw(double dbm) {
  return std::pow(10.0, dbm / 10.0);
}
inline double mw_to_dbm(double mw) {
  return 10.0 * std::log10(mw);
}
}  // namespace platoon::sidelink
