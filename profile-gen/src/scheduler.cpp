#include "platoon/sidelink/scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace platoon::sidelink {

std::uint32_t uniform_index(core::RandomStream& rng, std::uint32_t n) {
  const auto k = static_cast<std::uint32_t>(rng.uniform() * n);
  return std::min(k, n - 1);
}

int draw_reselection_counter(core::RandomStream& rng) {
  return kCounterMin + static_cast<int>(uniform_index(
                           rng, static_cast<std::uint32_t>(kCounterMax - kCounterMin + 1)));
}

Selection select_resource(const SelectionInput& in, core::RandomStream& rng) {
  const int total = in.window * in.subchannels;
  if (total <= 0 || static_cast<int>(in.unmonitored.size()) != in.window ||
      static_cast<int>(in.rssi_mw.size()) != total)
    throw std::invalid_argument("select_resource: inconsistent input sizes");
  const int needed = static_cast<int>(std::ceil(in.min_fraction * total - 1e-9));

  double strongest = -1e300;
  for (const SensedReservation& r : in.reservations) strongest = std::max(strongest, r.power_dbm);

  Selection out;
  out.excluded.assign(static_cast<std::size_t>(total), false);
  out.threshold_dbm = in.threshold_dbm;
  for (;;) {
    std::fill(out.excluded.begin(), out.excluded.end(), false);
    for (int w = 0; w < in.window; ++w)
      if (in.unmonitored[static_cast<std::size_t>(w)])
        for (int s = 0; s < in.subchannels; ++s)
          out.excluded[static_cast<std::size_t>(w * in.subchannels + s)] = true;
    for (const SensedReservation& r : in.reservations)
      if (r.power_dbm > out.threshold_dbm)
        out.excluded[static_cast<std::size_t>(r.subframe * in.subchannels + r.subchannel)] = true;
    const auto left = std::count(out.excluded.begin(), out.excluded.end(), false);
    // Once the threshold is above every sensed power only the unmonitored
    // subframes are excluded; raising it further changes nothing.
    if (left >= needed || out.threshold_dbm >= strongest) break;
    out.threshold_dbm += in.threshold_step_db;
  }

  std::vector<int> left;
  for (int c = 0; c < total; ++c)
    if (!out.excluded[static_cast<std::size_t>(c)]) left.push_back(c);
  if (left.empty()) {
    // Every subframe unmonitored (cannot happen with a 1000 ms window and at
    // most ten own transmissions in it): the MAC would still send; fall back
    // to every candidate.
    for (int c = 0; c < total; ++c) left.push_back(c);
  }
  if (static_cast<int>(left.size()) > needed) {
    const auto by_rssi = [&](int a, int b) {
      const double ra = in.rssi_mw[static_cast<std::size_t>(a)];
      const double rb = in.rssi_mw[static_cast<std::size_t>(b)];
      return ra != rb ? ra < rb : a < b;
    };
    std::nth_element(left.begin(), left.begin() + needed, left.end(), by_rssi);
    left.resize(static_cast<std::size_t>(needed));
  }
  std::sort(left.begin(), left.end());
  out.best = left;
  const int chosen = left[uniform_index(rng, static_cast<std::uint32_t>(left.size()))];
  out.subframe = chosen / in.subchannels;
  out.subchannel = chosen % in.subchannels;
  return out;
}

}  // namespace platoon::sidelink
