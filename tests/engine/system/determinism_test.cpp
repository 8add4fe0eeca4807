// Bitwise determinism (STYLE.md): the same input gives the same trajectory bit for bit at 1
// and 2 threads and after the particle storage order is permuted (compared by ID).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include "engine/core/random.hpp"
#include "tests/support/scenarios.hpp"

namespace aggfit::testing {
namespace {

struct Snapshot {
  std::vector<Vec3> x, v, w;  // by particle ID
  std::vector<Vec3> wall_force;
  double kinetic = 0;
};

// A compression: dense-ish gas squeezed by a moving lid, with friction, rolling and damping,
// long enough for many neighbor rebuilds and contact-history carries.
Snapshot run_compression(int threads, const std::vector<std::size_t>& order, bool sort = true,
                         double skin = 40e-9) {
  SystemOptions o = options_with(0.85, 0.4, 0.01);
  o.threads = threads;
  o.sort_particles = sort;
  o.skin = skin;
  auto ref = make_gas_in_box(o, 600, 5e-6, 1.0, 3);
  // Rebuild the same particles in the given storage order.
  auto s = make_system(o);
  const Particles& rp = ref->particles();
  for (std::size_t k : order)
    s->particles().add(rp.id[k], rp.position[k], rp.radius[k], silica().density, 0, rp.velocity[k]);
  for (const PlaneWall& w : ref->walls()) s->add_wall(w);
  s->add_motion(WallMotion(5, {0, 0, -10.0}, 3.0e-6, false));  // the lid (normal -z)
  s->initialize();
  s->run(11000);
  EXPECT_GT(s->neighbors().builds(), 5u);
  EXPECT_GT(s->contact_count(), 50u);
  Snapshot snap;
  const Particles& p = s->particles();
  snap.x.resize(p.size());
  snap.v.resize(p.size());
  snap.w.resize(p.size());
  for (std::size_t a = 0; a < p.size(); ++a) {
    snap.x[p.id[a]] = p.position[a];
    snap.v[p.id[a]] = p.velocity[a];
    snap.w[p.id[a]] = p.omega[a];
  }
  for (const PlaneWall& w : s->walls()) snap.wall_force.push_back(w.force);
  snap.kinetic = s->kinetic_energy();
  return snap;
}

bool bitwise_equal(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

void expect_identical(const Snapshot& a, const Snapshot& b) {
  EXPECT_TRUE(bitwise_equal(a.x, b.x)) << "positions";
  EXPECT_TRUE(bitwise_equal(a.v, b.v)) << "velocities";
  EXPECT_TRUE(bitwise_equal(a.w, b.w)) << "angular velocities";
  EXPECT_TRUE(bitwise_equal(a.wall_force, b.wall_force)) << "wall forces";
  EXPECT_EQ(std::memcmp(&a.kinetic, &b.kinetic, sizeof(double)), 0) << "kinetic energy";
}

std::vector<std::size_t> identity(std::size_t n) {
  std::vector<std::size_t> o(n);
  std::iota(o.begin(), o.end(), std::size_t{0});
  return o;
}

TEST(Determinism, SameTrajectoryAtOneAndTwoThreads) {
  const auto order = identity(600);
  const Snapshot one = run_compression(1, order);
  expect_identical(one, run_compression(2, order));
  expect_identical(one, run_compression(3, order));  // three blocks of ranks
}

TEST(Determinism, SameTrajectoryWhateverTheStorageOrder) {
  // Without spatial sorting the storage keeps the given (shuffled) order for the whole run;
  // with it, storage is re-sorted at every rebuild. All must agree bit for bit.
  auto shuffled = identity(600);
  Random rng(99);
  for (std::size_t k = shuffled.size() - 1; k > 0; --k)
    std::swap(shuffled[k], shuffled[rng.next() % (k + 1)]);
  const Snapshot a = run_compression(1, identity(600), false);
  expect_identical(a, run_compression(1, shuffled, false));
  expect_identical(a, run_compression(2, shuffled, false));
  expect_identical(a, run_compression(2, shuffled, true));
}

TEST(Determinism, SameTrajectoryWhateverTheNeighborSkin) {
  // The skin changes when lists are rebuilt and storage re-sorted, never a bit of the results
  // (the summation order, Particles::rank, is fixed by positions and IDs alone).
  const auto order = identity(600);
  expect_identical(run_compression(1, order), run_compression(1, order, true, 15e-9));
}

TEST(Determinism, TheComparisonCanFail) {
  // Guard for the helper itself: a different input must not compare equal.
  std::vector<Vec3> a(10, Vec3{0.1, 0.2, 0.3});
  std::vector<Vec3> b = a;
  EXPECT_TRUE(bitwise_equal(a, b));
  b[7].x = std::nextafter(b[7].x, 1.0);  // one ulp
  EXPECT_FALSE(bitwise_equal(a, b));
  EXPECT_FALSE(bitwise_equal(a, std::vector<Vec3>(9, Vec3{0.1, 0.2, 0.3})));
}

}  // namespace
}  // namespace aggfit::testing
