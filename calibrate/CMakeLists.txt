# aggfit::calibrate — measured data (import, cleaning, normalization) and the calibration
# layer: parameter space, objective, journal, evaluator, drivers. Sees the engine through
# config in, result out. NLopt and Ceres headers stay in the driver sources.
add_library(aggfit_calibrate STATIC
  experiment/text_file.cpp
  experiment/readers.cpp
  experiment/reader_parts.cpp
  experiment/hysitron_txt_reader.cpp
  experiment/hysitron_hld_reader.cpp
  experiment/csv_reader.cpp
  experiment/clean.cpp
  experiment/dataset.cpp
  experiment/data_file.cpp
  experiment/import.cpp
  experiment/experiment_schema.cpp
  core/design.cpp
  core/parameter_space.cpp
  core/target.cpp
  core/objective.cpp
  core/journal.cpp
  core/evaluator.cpp
  drivers/nlopt_driver.cpp
  drivers/ceres_driver.cpp
  drivers/bayes_driver.cpp
  core/calibration.cpp
  core/calibration_schema.cpp
  bayes/gaussian_process.cpp
  bayes/metropolis.cpp
  bayes/posterior.cpp
  sweep/sensitivity.cpp
  sweep/sweep.cpp
  sweep/sweep_schema.cpp
  schema.cpp
)
add_library(aggfit::calibrate ALIAS aggfit_calibrate)
target_include_directories(aggfit_calibrate PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/aggfit>)
target_link_libraries(aggfit_calibrate
  PUBLIC aggfit::engine OpenMP::OpenMP_CXX
  PRIVATE Ceres::ceres NLopt::nlopt
          $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:Boost::headers>
          $<BUILD_INTERFACE:aggfit_warnings>)
set_target_properties(aggfit_calibrate PROPERTIES EXPORT_NAME calibrate)
target_compile_definitions(aggfit_calibrate PRIVATE AGGFIT_VERSION="${PROJECT_VERSION}")
# The MPI backend (mpi.h only in mpi_cluster.cpp); without MPI the inert no_mpi.cpp.
if(AGGFIT_WITH_MPI)
  target_sources(aggfit_calibrate PRIVATE mpi/mpi_cluster.cpp)
  target_link_libraries(aggfit_calibrate PRIVATE MPI::MPI_CXX)
else()
  target_sources(aggfit_calibrate PRIVATE mpi/no_mpi.cpp)
endif()
