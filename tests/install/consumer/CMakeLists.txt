# A project outside aggfit that uses the installed libraries (tests/install/install_test.sh):
# find_package(aggfit) and its two targets, nothing else.
cmake_minimum_required(VERSION 3.25)
project(aggfit_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(aggfit 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE aggfit::calibrate aggfit::engine)
