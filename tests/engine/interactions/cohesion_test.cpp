// The cohesion slot (engine/interactions/cohesion.hpp): on when its law is, its pair and wall
// laws kept apart, force = -dU/dgap through the slot. (That it acts on bonded pairs too, so a
// breakage changes nothing in it, is tested on a system: tests/engine/system/cohesion_system_test.)
#include "engine/interactions/cohesion.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aggfit {
namespace {

VanDerWaals law(double hamaker) {
  VanDerWaals v;
  v.hamaker = hamaker;
  return v;
}

TEST(Cohesion, IsOnWhereItsLawIs) {
  const Cohesion c(law(6.5e-20), law(0.0));
  EXPECT_TRUE(c.on());
  EXPECT_FALSE(c.acts_on_walls());
  EXPECT_EQ(c.pair_range(), 10e-9);
  EXPECT_EQ(c.wall_range(), 0.0) << "no wall cohesion: walls reach no further than contact";
  const Cohesion off(law(0.0), law(0.0));
  EXPECT_FALSE(off.on());
  EXPECT_EQ(off.pair_range(), 0.0);
}

TEST(Cohesion, PairAndWallLawsAreKeptApart) {
  const Cohesion c(law(6.5e-20), law(2e-19));
  const double r = 200e-9, gap = 2e-9;
  EXPECT_EQ(c.pair_force(0.5 * r, gap), law(6.5e-20).force(0.5 * r, gap));
  EXPECT_EQ(c.wall_force(r, gap), law(2e-19).force(r, gap));
  EXPECT_EQ(c.wall_energy(r, gap), law(2e-19).energy(r, gap));
  EXPECT_TRUE(c.acts_on_walls());
  EXPECT_EQ(c.wall_range(), 10e-9);
  EXPECT_EQ(c.pair_force(0.5 * r, 10e-9), 0.0) << "zero at the cut-off";
}

TEST(Cohesion, ForceIsMinusTheGapDerivativeOfTheEnergy) {
  // Central differences, h = 1e-13 m on gaps of nm: truncation ~ (h/a)^2 ~ 1e-8 relative.
  const Cohesion c(law(6.5e-20), law(2e-19));
  const double r_eff = 100e-9, h = 1e-13;
  for (double gap : {0.6e-9, 1e-9, 3e-9, 9e-9}) {
    const double dp = -(c.pair_energy(r_eff, gap + h) - c.pair_energy(r_eff, gap - h)) / (2 * h);
    EXPECT_NEAR(dp, -c.pair_force(r_eff, gap), 1e-6 * c.pair_force(r_eff, gap)) << gap;
    const double dw = -(c.wall_energy(r_eff, gap + h) - c.wall_energy(r_eff, gap - h)) / (2 * h);
    EXPECT_NEAR(dw, -c.wall_force(r_eff, gap), 1e-6 * c.wall_force(r_eff, gap)) << gap;
  }
}

}  // namespace
}  // namespace aggfit
