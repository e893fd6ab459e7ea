#pragma once
#include <vector>

namespace platoon::core {

struct SpeedWaypoint {
  double t_s;
  double speed_mps;
};

// Leader speed, piecewise linear through increasing-time waypoints and
// constant outside them.
class LeaderProfile {
 public:
  LeaderProfile() = default;
  explicit LeaderProfile(std::vector<SpeedWaypoint> waypoints);  // throws if empty/unsorted

  double speed_at(double t_s) const;
  // Command that makes the double integrator hit speed_at(t + T) from v.
  double command(double t_s, double current_speed_mps, double step_s) const;
  double initial_speed() const { return speed_at(0.0); }
  const std::vector<SpeedWaypoint>& waypoints() const { return waypoints_; }

  // The paper's Fig. 4 profile: 20 m/s, down to 15, up to 25.
  static LeaderProfile paper_default();

 private:
  std::vector<SpeedWaypoint> waypoints_;
};

}  // namespace platoon::core
