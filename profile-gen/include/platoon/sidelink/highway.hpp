#pragma once
// The road: vehicles dropped uniformly at random on a ring of 2 x lanes lanes
// (wrap-around, so every vehicle sees the same traffic on both sides), and
// for each vehicle its neighbours within the radio range, nearest first.
#include <cstdint>
#include <vector>

#include "platoon/core/rng.hpp"
#include "platoon/sidelink/parameters.hpp"

namespace platoon::sidelink {

struct Position {
  double x_m = 0.0;  // along the ring, [0, road_length)
  double y_m = 0.0;  // across: lane centre
};

// round(density x road length) vehicles, each on a uniformly drawn lane at a
// uniformly drawn position. Throws ParameterError for invalid parameters.
std::vector<Position> place_vehicles(const Parameters& p, core::RandomStream& rng);

// Euclidean distance with the along-road offset taken around the ring.
double ring_distance(const Position& a, const Position& b, double road_length_m);

// Neighbour lists in one flat array: the neighbours of vehicle i are the
// slots [first[i], first[i + 1]), sorted by (distance, index). A slot also
// names the vehicle's own slot in the neighbour's list (its mirror), so state
// of a directed link and of its reverse live in flat arrays.
struct Neighbours {
  std::vector<std::uint32_t> first;    // vehicles + 1 entries
  std::vector<std::uint32_t> vehicle;  // per slot: the neighbour
  std::vector<double> distance_m;      // per slot
  std::vector<std::uint32_t> mirror;   // per slot: slot of i in the neighbour's list

  std::uint32_t vehicles() const { return static_cast<std::uint32_t>(first.size()) - 1; }
};

Neighbours build_neighbours(const std::vector<Position>& positions, double road_length_m,
                            double range_m);

}  // namespace platoon::sidelink
