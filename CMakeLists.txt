cmake_minimum_required(VERSION 3.22)
project(canyon VERSION 0.1.0 LANGUAGES CXX)

# canyon: tightly coupled GNSS RTK / INS / stereo-vision navigation for urban canyons.
# One static library per module (see docs/architecture.md); dependencies point leftwards:
#   common <- gnss <- solution <- eval <- apps

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CANYON_BUILD_TESTS "Build unit tests" ON)
option(CANYON_BUILD_BENCH "Build benchmarks" ON)
option(CANYON_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(CANYON_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

include(cmake/CanyonModule.cmake)

if(CANYON_BUILD_FUZZ)
  # Instrument the libraries too, so that libFuzzer gets coverage feedback from the readers.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
endif()
if(CANYON_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src/common)
add_subdirectory(src/imu)
add_subdirectory(src/gnss)
add_subdirectory(src/solution)
add_subdirectory(src/eval)
add_subdirectory(src/config)
add_subdirectory(src/estimator)
add_subdirectory(src/pipeline)
add_subdirectory(src/vision)
add_subdirectory(src/sim)
add_subdirectory(apps/canyon)

if(CANYON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CANYON_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
if(CANYON_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
