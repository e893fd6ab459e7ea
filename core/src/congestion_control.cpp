#include "platoon/core/congestion_control.hpp"

#include <algorithm>

namespace platoon::core {

double j2945_itt_ms(double smoothed_count, const CongestionControl& cc) {
  return std::min(cc.max_itt_ms, 100.0 * std::max(1.0, smoothed_count / cc.target_b));
}

void TransmitScheduler::update(unsigned vehicles_in_range, const CongestionControl& cc) {
  if (!cc.enabled) {
    itt_ms_ = step_ms_;
    transmits_ = true;
    credit_ = 1.0;
    return;
  }
  const double count =
      static_cast<double>(vehicles_in_range) + cc.background_density_veh_per_m * 2.0 * cc.range_m;
  smoothed_ = smoothed_ ? cc.lambda * count + (1.0 - cc.lambda) * *smoothed_ : count;
  itt_ms_ = j2945_itt_ms(*smoothed_, cc);
  // Quantized to slots: the credit grows by step/ITT per step and a
  // transmission spends one, so the mean rate is exactly 1/ITT.
  transmits_ = credit_ >= 1.0 - 1e-9;
  if (transmits_) credit_ -= 1.0;
  credit_ += step_ms_ / itt_ms_;
}

}  // namespace platoon::core
