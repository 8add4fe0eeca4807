// van der Waals law values against Eq. 16 (MODEL.md §4).
#include "engine/contact/van_der_waals.hpp"

#include <gtest/gtest.h>

#include "tests/support/close.hpp"

namespace aggfit::testing {
namespace {

TEST(VanDerWaals, ForceAtGapsAboveAtAndBelowZAndInOverlap) {
  const VanDerWaals v{6.5e-20, 0.4e-9, 10e-9};
  const double r = 100e-9;  // R* of two 400 nm spheres
  EXPECT_TRUE(IsClose(v.force(r, 2e-9), 6.5e-20 * r / (6 * 4e-18), 1e-15));
  const double at_z = 6.5e-20 * r / (6 * 0.16e-18);
  EXPECT_TRUE(IsClose(v.force(r, 0.4e-9), at_z, 1e-15));
  EXPECT_TRUE(IsClose(v.force(r, 0.1e-9), at_z, 1e-15)) << "a' = max(a, z)";
  EXPECT_TRUE(IsClose(v.force(r, -3e-9), at_z, 1e-15)) << "acts through overlap";
  // Equal spheres: the paper's A_H x / (24 a^2).
  EXPECT_TRUE(IsClose(v.force(r, 2e-9), 6.5e-20 * 400e-9 / (24 * 4e-18), 1e-15));
}

TEST(VanDerWaals, ContinuousAtZAndZeroFromTheCutOff) {
  const VanDerWaals v{6.5e-20, 0.4e-9, 10e-9};
  const double r = 100e-9, z = 0.4e-9;
  EXPECT_TRUE(IsClose(v.force(r, z * (1 + 1e-9)), v.force(r, z * (1 - 1e-9)), 3e-9));
  EXPECT_EQ(v.force(r, 10e-9), 0.0);
  EXPECT_EQ(v.force(r, 20e-9), 0.0);
  EXPECT_GT(v.force(r, 9.999e-9), 0.0);
  const VanDerWaals off{0.0, z, 10e-9};
  EXPECT_EQ(off.force(r, 1e-9), 0.0) << "A_H = 0 switches it off";
}

TEST(VanDerWaals, ForceIsMinusEnergyDerivativeAboveZ) {
  const VanDerWaals v{6.5e-20, 0.4e-9, 10e-9};
  const double r = 100e-9;
  for (double a : {0.5e-9, 2e-9, 8e-9}) {
    const double h = 1e-4 * a;
    const double du_da = (v.energy(r, a + h) - v.energy(r, a - h)) / (2 * h);
    EXPECT_TRUE(IsClose(v.force(r, a), du_da, 1e-7)) << "attraction: dU/da = F > 0";
  }
}

}  // namespace
}  // namespace aggfit::testing
