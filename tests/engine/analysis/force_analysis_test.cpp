// Snapshot force analyses against closed forms: a sphere squeezed between two plates has the
// Love–Weber stress sigma_zz = -2 F R' / V (two contacts, force F, lever R' each), no other
// component, and a force sum of 2F; a horizontal dimer pushed together by its Hertz contact
// carries a hoop-direction (Eq. 17–18) force of |F| when it lies across the load axis radius.
#include "engine/analysis/force_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/support/close.hpp"
#include "tests/support/scenarios.hpp"

namespace aggfit::testing {
namespace {

TEST(LoveWeber, SphereBetweenPlatesHasTheUniaxialStressOfItsContacts) {
  auto s = make_system(options_with(0.85, 0.4, 0.01));
  const double r = 200e-9, delta = 1e-9;
  s->particles().add(0, {0, 0, 0}, r, silica().density);
  PlaneWall floor, lid;
  floor.point = {0, 0, -(r - delta)};
  floor.material = 1;
  lid.point = {0, 0, r - delta};
  lid.normal = {0, 0, -1};
  lid.material = 1;
  s->add_wall(floor);
  s->add_wall(lid);
  s->initialize();
  const Snapshot snap = take_snapshot(*s, "t", 0.0, {0, 0, 0});
  const double f = s->law(0, 1).normal().force(r, delta);  // Hertz force of each plate
  const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double arm = r - 0.5 * delta;  // the contact point sits at R - delta/2 (MODEL.md §2)
  EXPECT_TRUE(IsClose(snap.stress[8], -2.0 * f * arm / volume, 1e-12));
  EXPECT_TRUE(IsClose(snap.stress_axial[0], -2.0 * f * arm / volume, 1e-12));
  for (int e : {0, 1, 2, 3, 4, 5, 6, 7}) EXPECT_NEAR(snap.stress[e], 0.0, 1e-12 * f / (r * r));
  EXPECT_TRUE(IsClose(snap.force_sum[0], 2.0 * f, 1e-12));
}

TEST(RadialForces, ContactAcrossTheMeridianCountsFully) {
  // Two overlapping spheres side by side along y at x = 1 um: their contact point lies on the
  // x axis (alpha = 0), the force along y (beta = +-90 deg): |F_t| = |F|.
  auto s = make_system(options_with(0.85, 0.4, 0.01));
  const double r = 200e-9, delta = 2e-9;
  s->particles().add(0, {1e-6, -(r - 0.5 * delta), 0}, r, silica().density);
  s->particles().add(1, {1e-6, r - 0.5 * delta, 0}, r, silica().density);
  s->initialize();
  const Snapshot snap = take_snapshot(*s, "t", 0.0, {0, 0, 0});
  const RadialProfile p = radial_forces(snap, 2 * r);
  const double f = s->law(0, 0).normal().force(0.5 * r, delta);
  ASSERT_EQ(p.count.size(), 3u);  // the ring 0.8-1.2 um holds the contact
  EXPECT_EQ(p.count[2], 1);
  EXPECT_TRUE(IsClose(p.mean_force[2], f, 1e-9));
}

}  // namespace
}  // namespace aggfit::testing
