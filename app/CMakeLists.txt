add_executable(aggfit main.cpp simulate_command.cpp generate_command.cpp indent_command.cpp
                      run_file.cpp speed_study.cpp summary.cpp config_loading.cpp progress.cpp
                      import_command.cpp synthesize_command.cpp
                      calibrate_command.cpp report.cpp sweep_command.cpp stop_signals.cpp)
target_compile_definitions(aggfit PRIVATE AGGFIT_VERSION="${PROJECT_VERSION}")
target_link_libraries(aggfit PRIVATE aggfit::engine aggfit::calibrate CLI11::CLI11 nlohmann_json::nlohmann_json
                                     aggfit_warnings)
