#include "platoon/core/ipg_profile.hpp"

#include <cmath>
#include <stdexcept>

namespace platoon::core {

const IpgTable& IpgProfile::nearest(double distance_m) const {
  if (tables.empty()) throw std::logic_error("IpgProfile::nearest: profile has no tables");
  const IpgTable* best = &tables.front();
  double best_distance = std::abs(best->distance_m - distance_m);
  for (const IpgTable& table : tables) {
    const double d = std::abs(table.distance_m - distance_m);
    // Ties go to the shorter distance.
    if (d < best_distance || (d == best_distance && table.distance_m < best->distance_m)) {
      best = &table;
      best_distance = d;
    }
  }
  return *best;
}

}  // namespace platoon::core
