#include "platoon/core/vehicle.hpp"

namespace platoon::core {

PlantState step_plant(const PlantState& state, double u_mps2, double step_s) {
  PlantState next;
  next.x_m = state.x_m + step_s * state.v_mps + 0.5 * step_s * step_s * u_mps2;
  next.v_mps = state.v_mps + step_s * u_mps2;
  next.a_mps2 = u_mps2;
  return next;
}

}  // namespace platoon::core
