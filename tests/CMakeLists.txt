include(GoogleTest)

add_library(aggfit_test_support STATIC support/close.cpp support/scenarios.cpp)
target_include_directories(aggfit_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aggfit_test_support PUBLIC aggfit::engine GTest::gtest PRIVATE aggfit_warnings)

# One executable per area keeps rebuilds small; tests mirror source paths.
function(aggfit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE aggfit_test_support GTest::gtest_main aggfit_warnings)
  target_compile_definitions(${name} PRIVATE
    AGGFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AGGFIT_BINARY="$<TARGET_FILE:aggfit>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

aggfit_test(support_test support/close_test.cpp)
aggfit_test(contact_test engine/contact/impact_test.cpp engine/contact/sliding_rolling_test.cpp
                         engine/contact/hertz_mindlin_test.cpp engine/contact/van_der_waals_test.cpp)
# It calls the 4-lane contact math directly (engine/core/lanes.hpp).
set_source_files_properties(engine/contact/hertz_mindlin_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
aggfit_test(neighbor_test engine/neighbor/neighbor_list_test.cpp)
aggfit_test(interactions_test engine/interactions/cohesion_test.cpp)
aggfit_test(system_test engine/system/energy_test.cpp engine/system/determinism_test.cpp engine/system/walls_test.cpp)
aggfit_test(core_test engine/core/units_test.cpp engine/core/random_test.cpp
            engine/core/parallel_test.cpp)
aggfit_test(config_test engine/config/config_test.cpp)
aggfit_test(io_test engine/io/particle_table_test.cpp engine/io/output_dir_test.cpp engine/io/hdf5_file_test.cpp)
aggfit_test(progress_test app/progress_test.cpp ${PROJECT_SOURCE_DIR}/app/progress.cpp)
aggfit_test(cli_test app/cli_test.cpp)
target_link_libraries(cli_test PRIVATE nlohmann_json::nlohmann_json aggfit::calibrate)
add_dependencies(cli_test aggfit)
aggfit_test(reliability_test app/reliability_test.cpp)
target_link_libraries(reliability_test PRIVATE nlohmann_json::nlohmann_json aggfit::calibrate)
add_dependencies(reliability_test aggfit)
aggfit_test(bad_input_test app/bad_input_test.cpp)
target_link_libraries(bad_input_test PRIVATE aggfit::calibrate)
add_dependencies(bad_input_test aggfit)
aggfit_test(bond_test engine/bonds/solid_bond_test.cpp engine/bonds/bonded_system_test.cpp)
aggfit_test(analysis_test engine/analysis/curve_test.cpp engine/analysis/force_analysis_test.cpp
            engine/analysis/ensemble_test.cpp engine/analysis/fragments_test.cpp)
aggfit_test(protocol_test engine/protocol/indentation_test.cpp
  engine/protocol/indentation_summary_test.cpp engine/protocol/equilibrated_start_test.cpp
  engine/protocol/quasi_static_test.cpp engine/protocol/relaxed_start_test.cpp)
aggfit_test(indent_cli_test app/indent_cli_test.cpp)
target_link_libraries(indent_cli_test PRIVATE nlohmann_json::nlohmann_json aggfit::calibrate)
add_dependencies(indent_cli_test aggfit)
aggfit_test(experiment_test calibrate/experiment/readers_test.cpp calibrate/experiment/clean_test.cpp
                            calibrate/experiment/fuzz_test.cpp calibrate/experiment/data_file_test.cpp)
target_link_libraries(experiment_test PRIVATE aggfit::calibrate)
aggfit_test(import_cli_test app/import_cli_test.cpp)
target_link_libraries(import_cli_test PRIVATE nlohmann_json::nlohmann_json aggfit::calibrate)
add_dependencies(import_cli_test aggfit)
aggfit_test(calibration_test calibrate/core/calibration_test.cpp calibrate/schema_test.cpp)
target_link_libraries(calibration_test PRIVATE aggfit::calibrate)
aggfit_test(bayes_test calibrate/bayes/bayes_test.cpp)
target_link_libraries(bayes_test PRIVATE aggfit::calibrate)
aggfit_test(calibrate_cli_test app/calibrate_cli_test.cpp)
target_link_libraries(calibrate_cli_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(calibrate_cli_test aggfit)
aggfit_test(sweep_test calibrate/sweep/sensitivity_test.cpp)
target_link_libraries(sweep_test PRIVATE aggfit::calibrate)
# The MPI wire format is a header without MPI: tested in every build.
aggfit_test(mpi_wire_test calibrate/mpi/wire_test.cpp)
target_link_libraries(mpi_wire_test PRIVATE aggfit::calibrate)
# The fallback of builds without MPI, compiled in every build (no aggfit::calibrate: with MPI
# that library holds the real backend).
aggfit_test(no_mpi_test calibrate/mpi/no_mpi_test.cpp ${PROJECT_SOURCE_DIR}/calibrate/mpi/no_mpi.cpp)
if(AGGFIT_WITH_MPI)
  # mpirun -n 3 --oversubscribe on this machine (docs/cluster.md).
  aggfit_test(mpi_cli_test app/mpi_cli_test.cpp)
  target_link_libraries(mpi_cli_test PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(mpi_cli_test PRIVATE AGGFIT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(mpi_cli_test aggfit)
endif()

# cmake --install, then a project outside aggfit built against the installed package with
# find_package(aggfit) and with pkg-config (tests/install/install_test.sh).
add_test(NAME Install.AConsumerBuildsAgainstTheInstalledPackage
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/install_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR} "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}")

# The Python module (python/) and examples/calibrate_three_files.py, against the CLI.
if(AGGFIT_BUILD_PYTHON)
  add_test(NAME Python.ModuleAndExample
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/python/test_aggfit.py -v)
  set_tests_properties(Python.ModuleAndExample PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;AGGFIT_BINARY=$<TARGET_FILE:aggfit>;AGGFIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
