#include <gtest/gtest.h>

#include "platoon/core/vehicle.hpp"

namespace platoon::core {
namespace {

TEST(Plant, OneStepExactZeroOrderHold) {
  const PlantState s{10.0, 20.0, -3.0};
  const PlantState n = step_plant(s, 2.0, 0.1);
  EXPECT_DOUBLE_EQ(n.x_m, 10.0 + 0.1 * 20.0 + 0.5 * 0.01 * 2.0);
  EXPECT_DOUBLE_EQ(n.v_mps, 20.0 + 0.1 * 2.0);
  EXPECT_EQ(n.a_mps2, 2.0);
}

TEST(Plant, ConstantCommandMatchesContinuousSolution) {
  // Exact ZOH: constant u over k steps gives x0 + v0 t + u t^2 / 2 exactly.
  PlantState s{-25.0, 15.0, 0.0};
  const double u = 0.7, T = 0.1;
  for (int k = 0; k < 100; ++k) s = step_plant(s, u, T);
  const double t = 10.0;
  EXPECT_NEAR(s.x_m, -25.0 + 15.0 * t + 0.5 * u * t * t, 1e-9);
  EXPECT_NEAR(s.v_mps, 15.0 + u * t, 1e-12);
  EXPECT_EQ(s.a_mps2, u);
}

}  // namespace
}  // namespace platoon::core
