#include "engine/core/parallel.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <vector>

namespace aggfit::testing {
namespace {

TEST(Parallel, ForVisitsEveryIndexOnceOnOneAndOnSeveralThreads) {
  for (const int threads : {1, 2, 3}) {
    std::vector<int> visits(1001, 0);
    parallel_for(visits.size(), threads, [&](std::size_t a) { ++visits[a]; });
    for (std::size_t a = 0; a < visits.size(); ++a) ASSERT_EQ(visits[a], 1) << a;
  }
  int calls = 0;
  parallel_for(0, 2, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(Parallel, OneThreadRunsInlineWithoutAnOpenMpRegion) {
  // The point of the helper: no team (and so no closing barrier's system call) on one thread.
  // omp_get_level() counts a team of one too (omp_in_parallel() does not: it is inactive).
  int deepest = -1;
  parallel_for(4, 1, [&](std::size_t) { deepest = std::max(deepest, omp_get_level()); });
  EXPECT_EQ(deepest, 0);
  int level_of_two = 0;
  parallel_for(2, 2, [&](std::size_t a) {
    if (a == 0) level_of_two = omp_get_level();
  });
  EXPECT_EQ(level_of_two, 1) << "several threads run in an OpenMP region";
}

TEST(Parallel, AnyFindsTheOneIndexThatHoldsWhereverItIs) {
  for (const int threads : {1, 2}) {
    for (const std::size_t hit : {std::size_t{0}, std::size_t{499}, std::size_t{999}}) {
      EXPECT_TRUE(parallel_any(1000, threads, [&](std::size_t a) { return a == hit; }));
    }
    EXPECT_FALSE(parallel_any(1000, threads, [](std::size_t) { return false; }));
    EXPECT_FALSE(parallel_any(0, threads, [](std::size_t) { return true; }));
  }
}

}  // namespace
}  // namespace aggfit::testing
