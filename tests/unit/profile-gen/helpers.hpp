#pragma once
// Shared pieces of the profile-gen unit tests: small, fast simulations and
// the TPM row of an i.i.d. link.
#include <cmath>
#include <vector>

#include "platoon/sidelink/parameters.hpp"

namespace platoon::sidelink::test {

// `density` on a ring of `road_m` (radio range half of it at most), `seconds`
// measured after 1 s of warm-up; everything else the defaults.
inline Parameters short_run(double density, double seconds, double road_m = 3000.0) {
  Parameters p;
  p.density_veh_per_m = density;
  p.road_length_m = road_m;
  if (p.radio_range_m > road_m / 2.0) p.radio_range_m = road_m / 2.0;
  p.seconds = seconds;
  p.warmup_s = 1.0;
  return p;
}

// A TPM row of an i.i.d. link delivering a share q of the steps: the
// geometric gap law truncated at 10 steps (every row the same).
inline std::vector<double> iid_row(double q) {
  std::vector<double> row(10);
  double sum = 0.0;
  for (int g = 1; g <= 10; ++g)
    sum += row[static_cast<std::size_t>(g - 1)] = q * std::pow(1.0 - q, g - 1);
  for (double& x : row) x /= sum;
  return row;
}

}  // namespace platoon::sidelink::test
