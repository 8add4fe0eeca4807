# The subcommands as a library (the aggfit binary and the Python module run the same code),
# and the binary: main.cpp parses the command line and maps errors to exit codes.
add_library(aggfit_app STATIC simulate_command.cpp generate_command.cpp indent_command.cpp
                              run_file.cpp speed_study.cpp summary.cpp config_loading.cpp
                              progress.cpp import_command.cpp synthesize_command.cpp
                              calibrate_command.cpp report.cpp sweep_command.cpp stop_signals.cpp)
target_compile_definitions(aggfit_app PRIVATE AGGFIT_VERSION="${PROJECT_VERSION}")
target_link_libraries(aggfit_app PUBLIC aggfit::engine aggfit::calibrate nlohmann_json::nlohmann_json
                                 PRIVATE aggfit_warnings)

add_executable(aggfit main.cpp)
target_compile_definitions(aggfit PRIVATE AGGFIT_VERSION="${PROJECT_VERSION}")
target_link_libraries(aggfit PRIVATE aggfit_app CLI11::CLI11 aggfit_warnings)
