cmake_minimum_required(VERSION 3.25)
# C is declared because PCL's CMake config needs MPI::MPI_C (see docs/BUILDING.md).
project(nbv_station VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NBV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NBV_BUILD_BENCHMARKS "Build the Google Benchmarks" ON)
option(NBV_WITH_ROS "Build the ROS 1 bridge (drivers/ros, station sim-robot --ros) where roscpp is found" ON)

add_compile_options(-Wall -Wextra)

# The whole program and its tests under AddressSanitizer and UndefinedBehaviorSanitizer:
#   cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNBV_SANITIZE=ON -DNBV_BUILD_BENCHMARKS=OFF
# (docs/FUZZING.md: what it runs and what it found). A sanitizer's report ends the run (no recovery).
option(NBV_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(NBV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(engine)
add_subdirectory(drivers)
add_subdirectory(station)
add_subdirectory(assets)

if(NBV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
