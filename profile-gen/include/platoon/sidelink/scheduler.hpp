#pragma once
// Sensing-based semi-persistent scheduling of LTE-V2X mode 4: the resource
// (re)selection of TS 36.213 s14.1.1.6 and the reselection counter of
// TS 36.321 s5.14.1.1, as pure functions of what the vehicle sensed.
#include <cstdint>
#include <vector>

#include "platoon/core/rng.hpp"

namespace platoon::sidelink {

// A reservation the vehicle learnt from a decoded SCI in its sensing window:
// the candidate subframe it occupies (0-based within the selection window),
// its subchannel and the PSSCH power it was received with.
struct SensedReservation {
  int subframe = 0;
  int subchannel = 0;
  double power_dbm = 0.0;
};

// Everything the selection at subframe n looks at. The selection window is
// the `window` subframes n+1 ... n+window; candidate c = subframe * subchannels
// + subchannel.
struct SelectionInput {
  int window = 100;
  int subchannels = 4;
  std::vector<bool> unmonitored;                // per window subframe: the vehicle
                                                // transmitted (did not listen) in a
                                                // sensing-window subframe it maps to
  std::vector<SensedReservation> reservations;  // from the last reservation period
  std::vector<double> rssi_mw;                  // per candidate: S-RSSI averaged over
                                                // the sensing window
  double threshold_dbm = -89.2;                 // initial exclusion threshold
  double threshold_step_db = 3.0;
  double min_fraction = 0.2;  // of all candidates, after exclusion
};

struct Selection {
  int subframe = 0;  // within the window
  int subchannel = 0;
  double threshold_dbm = 0.0;  // after the 3 dB raises
  std::vector<bool> excluded;  // per candidate, at that threshold
  std::vector<int> best;       // the candidates picked from (lowest RSSI), ascending
};

// Step 1 (PHY, 36.213): exclude the unmonitored subframes and every candidate
// reserved with a power above the threshold; while fewer than min_fraction of
// the candidates remain, raise the threshold by threshold_step_db.
// Step 2: keep the min_fraction of all candidates with the lowest RSSI among
// those left (ties by candidate index). MAC (36.321): pick one uniformly.
Selection select_resource(const SelectionInput& in, core::RandomStream& rng);

// SL_RESOURCE_RESELECTION_COUNTER for reservation periods >= 100 ms:
// uniform on 5..15.
inline constexpr int kCounterMin = 5;
inline constexpr int kCounterMax = 15;
int draw_reselection_counter(core::RandomStream& rng);

// Uniform integer in [0, n), n > 0 (floor of a uniform double: no modulo bias
// worth the name for the n used here, and the same on every platform).
std::uint32_t uniform_index(core::RandomStream& rng, std::uint32_t n);

}  // namespace platoon::sidelink
