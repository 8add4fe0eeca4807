// Built without MPI (AGGFIT_WITH_MPI off): no process is an MPI rank, studies keep the OpenMP
// backend (calibrate/mpi/cluster.hpp).
#include <stdexcept>

#include "calibrate/mpi/cluster.hpp"

namespace aggfit::mpi {

bool built_with_mpi() { return false; }
Session::Session(int&, char**&) {}
Session::~Session() = default;
bool active() { return false; }
int rank() { return 0; }
int size() { return 1; }
EvaluatorFactory backend(const Options&) { return {}; }
int serve(const std::function<WorkerStudy()>&) {
  throw std::logic_error("aggfit::mpi::serve without MPI: no process is a worker rank");
}

}  // namespace aggfit::mpi
