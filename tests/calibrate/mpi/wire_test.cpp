// The MPI wire format (calibrate/mpi/wire.hpp), without MPI: what rank 0 sends arrives bitwise,
// and a damaged message is refused instead of read past its end.
#include "calibrate/mpi/wire.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace aggfit::mpi {
namespace {

TEST(MpiWire, ACandidateAndASeedRunRoundTripBitwise) {
  Candidate c;
  c.x = {25.0, 1.0 / 3.0, -0.0, std::numeric_limits<double>::denorm_min()};
  c.seeds = {1, 2, 3};
  c.phase = "jacobian";
  c.order = {2, 7, -1};
  SeedRun run;
  run.error = "no force on the punch (F_max = 0)";
  run.loading = {0.0, 0.5, 1.0};
  run.unloading = {1.0, std::nan("")};
  run.f_max = 5.79e-6;
  run.e_el = 1.72e-19;
  run.e_pl = 6.98e-13;
  run.breakage_ratio = 0.79;
  run.breakage_force = 4.2e-6;
  run.intact = 0.7389;
  run.kinetic_to_work = 0.0099;
  run.unrelaxed_holds = 2;
  run.drift = 0.022;
  run.unconverged_start = 1;
  run.wall_seconds = 66.9;
  Writer w;
  put(w, c);
  put(w, run);
  Reader r(w.bytes());
  Candidate c2;
  SeedRun run2;
  get(r, c2);
  get(r, run2);
  ASSERT_EQ(c2.x.size(), c.x.size());
  EXPECT_EQ(0, std::memcmp(c2.x.data(), c.x.data(), c.x.size() * sizeof(double)));
  EXPECT_EQ(c2.seeds, c.seeds);
  EXPECT_EQ(c2.phase, c.phase);
  EXPECT_EQ(c2.order, c.order);
  EXPECT_EQ(run2.error, run.error);
  EXPECT_EQ(run2.loading, run.loading);
  ASSERT_EQ(run2.unloading.size(), 2u);
  EXPECT_TRUE(std::isnan(run2.unloading[1]));
  for (auto [a, b] : {std::pair{run2.f_max, run.f_max},
                      {run2.e_el, run.e_el},
                      {run2.e_pl, run.e_pl},
                      {run2.breakage_ratio, run.breakage_ratio},
                      {run2.breakage_force, run.breakage_force},
                      {run2.intact, run.intact},
                      {run2.kinetic_to_work, run.kinetic_to_work},
                      {run2.unrelaxed_holds, run.unrelaxed_holds},
                      {run2.drift, run.drift},
                      {run2.unconverged_start, run.unconverged_start},
                      {run2.wall_seconds, run.wall_seconds}})
    EXPECT_EQ(a, b);
}

TEST(MpiWire, ATruncatedMessageIsRefusedAtEveryLength) {
  Candidate c;
  c.x = {1, 2};
  c.seeds = {4};
  c.phase = "design";
  Writer w;
  put(w, c);
  const std::vector<char>& whole = w.bytes();
  for (std::size_t n = 0; n < whole.size(); ++n) {
    const std::vector<char> part(whole.begin(), whole.begin() + static_cast<long>(n));
    Reader r(part);
    Candidate out;
    EXPECT_THROW(get(r, out), std::runtime_error) << n << " of " << whole.size() << " bytes";
  }
}

TEST(MpiWire, ACorruptCountDoesNotAllocateWithoutBound) {
  Writer w;
  w.put(std::uint64_t{1} << 60);  // a vector "of 2^60 elements" with nothing after it
  Reader r(w.bytes());
  std::vector<double> v;
  EXPECT_THROW(r.get(v), std::runtime_error);
}

}  // namespace
}  // namespace aggfit::mpi
