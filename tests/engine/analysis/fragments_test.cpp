// The pieces intact bonds hold together, against hand counts: a chain cut in two, a network with
// every bond broken, a star that keeps its centre; mass-weighted shifts of pieces moved by known
// vectors, and the share that moved further than a distance.
#include "engine/analysis/fragments.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace aggfit::testing {
namespace {

TEST(Fragments, AChainCutInTheMiddleIsTwoPiecesAndItsShiftsAreMassWeighted) {
  // 0-1-2-3-4 with the bond 2-3 broken: {0, 1, 2} (masses 1, 1, 2) and {3, 4} (masses 3, 1).
  // The first piece's particles move by (1, 0, 5), (1, 0, 5), (4, 0, 5): its centre by
  // (10/4, 0, 5); the second stays put.
  const std::vector<double> mass{1, 1, 2, 3, 1};
  const std::vector<Vec3> start(5, Vec3{1, 2, 3});
  std::vector<Vec3> end = start;
  end[0] += Vec3{1, 0, 5};
  end[1] += Vec3{1, 0, 5};
  end[2] += Vec3{4, 0, 5};
  const Fragments f = find_fragments(mass, start, end, {0, 1, 2, 3}, {1, 2, 3, 4}, {1, 1, 0, 1});
  ASSERT_EQ(f.count(), 2u);
  EXPECT_EQ(f.initial_count, 1u) << "every bond intact: one piece";
  EXPECT_EQ(f.pieces[0].particles, 3u);  // mass 4 against 4: the tie keeps particle 0's first
  EXPECT_EQ(f.pieces[1].particles, 2u);
  EXPECT_DOUBLE_EQ(f.pieces[0].mass_share, 0.5);
  EXPECT_DOUBLE_EQ(f.largest_share(), 0.5);
  EXPECT_DOUBLE_EQ(f.pieces[0].shift.x, 2.5);
  EXPECT_DOUBLE_EQ(f.pieces[0].shift.z, 5.0);
  EXPECT_DOUBLE_EQ(f.pieces[0].lateral_shift(), 2.5) << "the vertical shift is not lateral";
  EXPECT_DOUBLE_EQ(f.pieces[1].lateral_shift(), 0.0);
  EXPECT_DOUBLE_EQ(f.moved_share(2.0), 0.5);
  EXPECT_DOUBLE_EQ(f.moved_share(3.0), 0.0);
}

TEST(Fragments, EveryBondBrokenLeavesEachParticleAPieceOfItsOwn) {
  const std::vector<double> mass{2, 1, 1};
  const std::vector<Vec3> x(3);
  const Fragments f = find_fragments(mass, x, x, {0, 1, 0}, {1, 2, 2}, {0, 0, 0});
  ASSERT_EQ(f.count(), 3u);
  EXPECT_EQ(f.initial_count, 1u);
  EXPECT_DOUBLE_EQ(f.largest_share(), 0.5);  // the heaviest particle first
  EXPECT_EQ(f.pieces[0].particles, 1u);
}

TEST(Fragments, PiecesDoNotDependOnTheBondOrderAndUnbondedParticlesCountAlone) {
  // A star 0-{1, 2, 3} listed in two orders, its 0-3 bond broken, and particle 4 never bonded:
  // {0, 1, 2}, {3}, {4}; before the test {0, 1, 2, 3}, {4}.
  const std::vector<double> mass(5, 1.0);
  const std::vector<Vec3> x(5);
  const Fragments a = find_fragments(mass, x, x, {0, 0, 0}, {1, 2, 3}, {1, 1, 0});
  const Fragments b = find_fragments(mass, x, x, {3, 2, 1}, {0, 0, 0}, {0, 1, 1});
  for (const Fragments* f : {&a, &b}) {
    ASSERT_EQ(f->count(), 3u);
    EXPECT_EQ(f->initial_count, 2u);
    EXPECT_EQ(f->pieces[0].particles, 3u);
    EXPECT_DOUBLE_EQ(f->pieces[0].mass_share, 0.6);
    EXPECT_EQ(f->pieces[1].particles, 1u);
    EXPECT_EQ(f->pieces[2].particles, 1u);
  }
}

}  // namespace
}  // namespace aggfit::testing
