add_executable(compress_bench compress_bench.cpp)
target_link_libraries(compress_bench PRIVATE aggfit::engine aggfit_warnings)
add_executable(bonded_bench bonded_bench.cpp)
target_link_libraries(bonded_bench PRIVATE aggfit::engine aggfit_warnings)
