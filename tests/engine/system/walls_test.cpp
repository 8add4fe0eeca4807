// Walls: the force a wall receives is the reaction of what it does to the particles, walls
// move as prescribed, and the whole system obeys action = reaction.
#include <gtest/gtest.h>

#include "tests/support/close.hpp"
#include "tests/support/scenarios.hpp"

namespace aggfit::testing {
namespace {

TEST(WallMotion, TravelsThenReversesAndStopsAtTheStart) {
  WallMotion m(0, {0, 0, -2.0}, 1e-6, true);
  double z = 0;
  const double dt = 3e-8;  // 1e-6 / (2 * 3e-8) is not an integer: the last step is shortened
  for (int k = 0; k < 200; ++k) z += m.next_velocity(dt).z * dt;
  EXPECT_TRUE(IsClose(z, 0.0, 0.0, 1e-18)) << "back at the start";
  WallMotion one_way(0, {0, 0, -2.0}, 1e-6, false);
  z = 0;
  for (int k = 0; k < 200; ++k) z += one_way.next_velocity(dt).z * dt;
  EXPECT_TRUE(IsClose(z, -1e-6, 1e-12)) << "stops after exactly `travel`";
}

TEST(Walls, TotalMomentumChangeEqualsMinusWallImpulse) {
  // Particles + walls exchange forces only: d/dt (sum m v) = -(sum of wall forces), to
  // round-off. Integrated over 2000 steps with the recorded wall forces.
  auto s = make_gas_in_box(options_with(0.85, 0.4, 0.01), 300, 3.5e-6, 2.0, 21);
  s->initialize();
  auto momentum = [&] {
    Vec3 p;
    for (std::size_t a = 0; a < s->particles().size(); ++a)
      p += s->particles().mass[a] * s->particles().velocity[a];
    return p;
  };
  auto wall_total = [&] {
    Vec3 f;
    for (const PlaneWall& w : s->walls()) f += w.force;
    return f;
  };
  const Vec3 p0 = momentum();
  Vec3 impulse;
  Vec3 f_prev = wall_total();
  double scale = 0;
  for (int k = 0; k < 2000; ++k) {
    s->step();
    const Vec3 f = wall_total();
    impulse += 0.5 * s->time_step() * (f_prev + f);  // Verlet kicks: half old, half new force
    scale = std::max(scale, norm(f) * s->time_step());
    f_prev = f;
  }
  const Vec3 dp = momentum() - p0;
  EXPECT_GT(s->wall_contact_count() + 0u, 0u);
  EXPECT_TRUE(IsClose(norm(dp + impulse), 0.0, 0.0, 1e-9 * (norm(dp) + scale)));
}

TEST(Walls, MovingWallReachesADistantParticleAndBouncesIt) {
  // A wall starting 1 um below a resting sphere and moving up at 1 m/s: contacts are found
  // across many wall-list rebuilds, and an elastic bounce off an infinitely heavy wall gives
  // the sphere twice the wall speed. Tolerance 1e-3: time discretization at 0.2 Rayleigh.
  auto s = make_system(options_with(1.0, 0.0, 0.0));
  PlaneWall w;
  w.material = 1;
  w.point = {0, 0, -1e-6};
  w.velocity = {0, 0, 1.0};
  s->add_wall(w);
  s->particles().add(0, {0, 0, 200e-9}, 200e-9, silica().density);
  s->initialize();
  s->run(40000);  // 1.5 us: the wall travels 1.5 um
  EXPECT_GT(s->neighbors().builds(), 20u) << "the wall moved past the skin many times";
  EXPECT_TRUE(IsClose(s->particles().velocity[0].z, 2.0, 1e-3));
}

TEST(Walls, StaticSphereOnWallCarriesItsWeight) {
  SystemOptions o = options_with(0.3, 0.4, 0.01);
  o.gravity = {0, 0, -9.81};
  auto s = make_system(o);
  PlaneWall w;
  w.material = 1;
  s->add_wall(w);
  const double r = 1e-3;
  s->particles().add(0, {0, 0, r}, r, silica().density);
  s->initialize();
  s->run(20000);
  const double weight = s->particles().mass[0] * 9.81;
  EXPECT_TRUE(IsClose(s->walls()[0].force.z, -weight, 1e-3)) << "the wall is pushed down";
  EXPECT_TRUE(IsClose(s->particles().velocity[0].z, 0.0, 0.0, 1e-6)) << "at rest";
}

TEST(SystemOptions, ValidationNamesTheFieldTheValueAndTheRule) {
  EXPECT_EQ(SystemOptions{}.validate(), "");
  SystemOptions o;
  o.bond.radius = -1e-9;
  EXPECT_EQ(o.validate(), "bond.radius = -1e-09: must be > 0");
  o = SystemOptions{};
  o.vdw.cutoff = 0.1e-9;
  EXPECT_EQ(o.validate().rfind("vdw.cutoff = ", 0), 0u);
  o = SystemOptions{};
  o.interaction.restitution = 0.0;
  try {
    System s(o, {silica()});
    FAIL() << "accepted e = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "SystemOptions.material.restitution = 0: must be in (0, 1]");
  }
}

}  // namespace
}  // namespace aggfit::testing
