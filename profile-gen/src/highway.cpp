#include "platoon/sidelink/highway.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace platoon::sidelink {

std::vector<Position> place_vehicles(const Parameters& p, core::RandomStream& rng) {
  validate(p);
  const auto count = static_cast<std::size_t>(std::llround(p.density_veh_per_m * p.road_length_m));
  const int lanes = 2 * p.lanes_per_direction;
  std::vector<Position> out(count);
  for (Position& v : out) {
    const auto lane = std::min(static_cast<int>(rng.uniform() * lanes), lanes - 1);
    v.y_m = p.lane_width_m * (lane + 0.5);
    v.x_m = rng.uniform() * p.road_length_m;
  }
  return out;
}

double ring_distance(const Position& a, const Position& b, double road_length_m) {
  double dx = std::abs(a.x_m - b.x_m);
  dx = std::min(dx, road_length_m - dx);
  return std::hypot(dx, a.y_m - b.y_m);
}

Neighbours build_neighbours(const std::vector<Position>& positions, double road_length_m,
                            double range_m) {
  if (!(road_length_m >= 2.0 * range_m))
    throw std::invalid_argument("build_neighbours: the ring must be at least twice the range");
  const auto n = static_cast<std::uint32_t>(positions.size());
  // Vehicles in ring order, to visit only the ones within range along the road.
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return positions[a].x_m != positions[b].x_m ? positions[a].x_m < positions[b].x_m : a < b;
  });
  std::vector<std::uint32_t> rank(n);
  for (std::uint32_t k = 0; k < n; ++k) rank[order[k]] = k;

  struct Entry {
    double distance;
    std::uint32_t vehicle;
  };
  std::vector<std::vector<Entry>> lists(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    auto& list = lists[i];
    // Walk forward, then backward around the ring, until out of range along
    // the road; each other vehicle is met at most once (ring >= 2 range).
    for (const int direction : {+1, -1}) {
      for (std::uint32_t step = 1; step < n; ++step) {
        const std::uint32_t k = direction > 0 ? (rank[i] + step) % n : (rank[i] + n - step) % n;
        const std::uint32_t j = order[k];
        double along = std::abs(positions[j].x_m - positions[i].x_m);
        along = std::min(along, road_length_m - along);
        if (along > range_m) break;
        const double d = ring_distance(positions[i], positions[j], road_length_m);
        if (d <= range_m) list.push_back({d, j});
      }
    }
    std::sort(list.begin(), list.end(), [](const Entry& a, const Entry& b) {
      return a.distance != b.distance ? a.distance < b.distance : a.vehicle < b.vehicle;
    });
    // Forward and backward walks meet when everything is within range.
    list.erase(std::unique(list.begin(), list.end(),
                           [](const Entry& a, const Entry& b) { return a.vehicle == b.vehicle; }),
               list.end());
  }

  Neighbours out;
  out.first.resize(n + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i)
    out.first[i + 1] = out.first[i] + static_cast<std::uint32_t>(lists[i].size());
  const std::uint32_t slots = out.first[n];
  out.vehicle.resize(slots);
  out.distance_m.resize(slots);
  out.mirror.resize(slots);
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t k = 0; k < lists[i].size(); ++k) {
      out.vehicle[out.first[i] + k] = lists[i][k].vehicle;
      out.distance_m[out.first[i] + k] = lists[i][k].distance;
    }
  // Mirror slots by binary search on the same (distance, index) key: the
  // distance is computed from the same operands both ways, so it is equal.
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t s = out.first[i]; s < out.first[i + 1]; ++s) {
      const std::uint32_t j = out.vehicle[s];
      const auto begin = lists[j].begin();
      const auto it = std::lower_bound(
          begin, lists[j].end(), Entry{out.distance_m[s], i}, [](const Entry& a, const Entry& b) {
            return a.distance != b.distance ? a.distance < b.distance : a.vehicle < b.vehicle;
          });
      if (it == lists[j].end() || it->vehicle != i)
        throw std::logic_error("build_neighbours: asymmetric neighbour lists");
      out.mirror[s] = out.first[j] + static_cast<std::uint32_t>(it - begin);
    }
  return out;
}

}  // namespace platoon::sidelink
