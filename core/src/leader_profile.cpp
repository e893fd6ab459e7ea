#include "platoon/core/leader_profile.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace platoon::core {

LeaderProfile::LeaderProfile(std::vector<SpeedWaypoint> waypoints)
    : waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) throw std::invalid_argument("LeaderProfile: no waypoints");
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    if (!std::isfinite(waypoints_[i].t_s) || !std::isfinite(waypoints_[i].speed_mps))
      throw std::invalid_argument("LeaderProfile: waypoint not finite");
    if (i > 0 && !(waypoints_[i].t_s > waypoints_[i - 1].t_s))
      throw std::invalid_argument("LeaderProfile: waypoint times must be strictly increasing");
  }
}

double LeaderProfile::speed_at(double t_s) const {
  if (waypoints_.empty()) return 0.0;
  if (t_s <= waypoints_.front().t_s) return waypoints_.front().speed_mps;
  if (t_s >= waypoints_.back().t_s) return waypoints_.back().speed_mps;
  for (std::size_t i = 1; i < waypoints_.size(); ++i) {
    const SpeedWaypoint& b = waypoints_[i];
    if (t_s <= b.t_s) {
      const SpeedWaypoint& a = waypoints_[i - 1];
      const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
      return a.speed_mps + w * (b.speed_mps - a.speed_mps);
    }
  }
  return waypoints_.back().speed_mps;
}

double LeaderProfile::command(double t_s, double current_speed_mps, double step_s) const {
  return (speed_at(t_s + step_s) - current_speed_mps) / step_s;
}

LeaderProfile LeaderProfile::paper_default() {
  return LeaderProfile({{0.0, 20.0}, {10.0, 20.0}, {20.0, 15.0}, {30.0, 15.0}, {45.0, 25.0}});
}

}  // namespace platoon::core
