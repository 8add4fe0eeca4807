# aggfit::engine — the DEM engine: particles, neighbor search, contact laws, walls, integrator,
# config, packings and I/O. One static library; heavy dependencies stay in the .cpp files.
add_library(aggfit_engine STATIC
  core/units.cpp
  core/checked.cpp
  core/provenance.cpp
  ${PROJECT_BINARY_DIR}/generated/version.cpp
  config/schema.cpp
  config/engine_schema.cpp
  config/config.cpp
  config/system_from_config.cpp
  particles/particles.cpp
  contact/material.cpp
  contact/contact_batch.cpp
  contact/hertz_mindlin.cpp
  neighbor/cell_list.cpp
  neighbor/neighbor_list.cpp
  walls/plane_wall.cpp
  system/system.cpp
  system/force_pass.cpp
  system/system_binding.cpp
  integrate/velocity_verlet.cpp
  bonds/solid_bond.cpp
  bonds/bond_table.cpp
  bonds/bond_batch.cpp
  packing/random_packing.cpp
  packing/lattice.cpp
  io/durable_file.cpp
  io/output_dir.cpp
  io/hdf5_file.cpp
  io/particle_table.cpp
  protocol/simulate_scenario.cpp
  protocol/aggregate_builder.cpp
  analysis/structure.cpp
  analysis/fragments.cpp
  analysis/curve.cpp
  analysis/resample.cpp
  analysis/ensemble.cpp
  protocol/indentation.cpp
  protocol/relaxed_start.cpp
  protocol/punch_protocol.cpp
  protocol/indentation_recorders.cpp
  protocol/indentation_summary.cpp
  protocol/run_status.cpp
  analysis/force_analysis.cpp
  analysis/series_recorder.cpp
)
add_dependencies(aggfit_engine aggfit_version)  # generated/version.cpp, refreshed each build
add_library(aggfit::engine ALIAS aggfit_engine)
# Headers as #include "engine/...": the source tree, or include/aggfit once installed.
target_include_directories(aggfit_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/aggfit>)
# A static library's private links are its users' links too; header-only ones are not.
target_link_libraries(aggfit_engine
  PUBLIC OpenMP::OpenMP_CXX
  PRIVATE HDF5::HDF5 yaml-cpp $<BUILD_INTERFACE:aggfit_warnings>)
set_target_properties(aggfit_engine PROPERTIES EXPORT_NAME engine)
# The 4-lane kernels (engine/core/lanes.hpp) are inline-only; GCC's ABI note does not apply.
# sqrt never sets errno there, so the lanes' square roots become one vector instruction.
set_source_files_properties(
  bonds/solid_bond.cpp bonds/bond_batch.cpp contact/hertz_mindlin.cpp contact/contact_batch.cpp
  PROPERTIES COMPILE_OPTIONS "-Wno-psabi;-fno-math-errno")
