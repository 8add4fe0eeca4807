// The build without MPI (AGGFIT_WITH_MPI off): calibrate/mpi/no_mpi.cpp, compiled here in every
// build so the default stays buildable, leaves every process a plain one, even under a launcher's
// environment, and studies keep their OpenMP backend.
#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>

#include "calibrate/mpi/cluster.hpp"

namespace aggfit::mpi {
namespace {

TEST(NoMpi, EveryProcessIsAPlainOne) {
  setenv("OMPI_COMM_WORLD_SIZE", "3", 1);  // as if mpirun had started it
  int argc = 1;
  char name[] = "aggfit";
  char* args[] = {name, nullptr};
  char** argv = args;
  {
    const Session session(argc, argv);
    EXPECT_FALSE(built_with_mpi());
    EXPECT_FALSE(active());
    EXPECT_FALSE(is_worker());
    EXPECT_EQ(rank(), 0);
    EXPECT_EQ(size(), 1);
    EXPECT_FALSE(static_cast<bool>(backend(Options{})));  // the study's default: OpenMP
    EXPECT_THROW(serve([] { return WorkerStudy{}; }), std::logic_error);
  }
  unsetenv("OMPI_COMM_WORLD_SIZE");
}

}  // namespace
}  // namespace aggfit::mpi
