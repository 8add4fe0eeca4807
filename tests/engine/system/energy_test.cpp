// Energy conservation of the integrator with conservative contacts (MODEL.md §6): with e = 1
// and mu_s = mu_r = 0 the only forces are Hertz springs (particle–particle and particle–wall),
// so kinetic + strain energy is conserved by velocity Verlet up to its O(dt^2) shadow-energy
// oscillation. Bound 1e-4 relative over 1e5 steps (the issue's).
#include <gtest/gtest.h>

#include "tests/support/close.hpp"
#include "tests/support/scenarios.hpp"

namespace aggfit::testing {
namespace {

TEST(EnergyConservation, ElasticFrictionlessGasInABoxOver1e5Steps) {
  auto s = make_gas_in_box(options_with(1.0, 0.0, 0.0), 1000, 7e-6, 2.0, 42);
  s->initialize();
  const double e0 = s->kinetic_energy() + s->contact_energy();
  double worst = 0.0;
  std::size_t collisions_seen = 0;
  for (int block = 0; block < 100; ++block) {
    s->run(1000);
    const double e = s->kinetic_energy() + s->contact_energy();
    worst = std::max(worst, std::fabs(e - e0) / e0);
    collisions_seen += s->contact_count() + s->wall_contact_count();
  }
  EXPECT_EQ(s->step_count(), 100000u);
  EXPECT_GT(collisions_seen, 100u) << "the gas must actually collide for this to mean anything";
  EXPECT_LT(worst, 1e-4) << "max relative energy error over the run";
  std::printf("max relative energy drift over 1e5 steps: %.3g\n", worst);
}

TEST(EnergyConservation, DampingAndFrictionOnlyEverRemoveEnergy) {
  // The dissipative counterpart: with e < 1 and friction the total energy never rises
  // beyond the integrator's own oscillation (1e-6 of E0, two orders below the drift bound).
  auto s = make_gas_in_box(options_with(0.5, 0.4, 0.01), 500, 5e-6, 2.0, 7);
  s->initialize();
  const double e0 = s->kinetic_energy() + s->contact_energy();
  double previous = e0;
  for (int block = 0; block < 20; ++block) {
    s->run(1000);
    const double e = s->kinetic_energy() + s->contact_energy();
    EXPECT_LT(e, previous + 1e-6 * e0) << "block " << block;
    previous = e;
  }
  EXPECT_LT(previous, 0.9 * e0) << "collisions dissipated energy";
}

}  // namespace
}  // namespace aggfit::testing
