cmake_minimum_required(VERSION 3.25)
project(ft4dem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FT4DEM_WITH_MPI "Build the MPI study runner (Open MPI)" ON)
option(FT4DEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FT4DEM_BUILD_BENCH "Build the Google Benchmark suite" ON)

# Checking builds (clang; `make test-sanitize`, `make fuzz`, docs/fuzzing.md):
# FT4DEM_SANITIZE=address,undefined or thread builds everything at -O1 -g with those sanitizers,
# undefined behaviour fatal (-fno-sanitize-recover=all). FT4DEM_FUZZ=ON builds the libFuzzer
# targets of tests/fuzz, the libraries instrumented for coverage, with
# FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION defined (state files then skip their CRC).
set(FT4DEM_SANITIZE "" CACHE STRING "Sanitizers of a checking build: address,undefined or thread (clang)")
option(FT4DEM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; implies address,undefined)" OFF)
if(FT4DEM_FUZZ)
  set(FT4DEM_SANITIZE "address,undefined")
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_compile_definitions(FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
endif()
if(FT4DEM_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FT4DEM_SANITIZE/FT4DEM_FUZZ need clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-O1 -g -fno-omit-frame-pointer -fsanitize=${FT4DEM_SANITIZE} -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${FT4DEM_SANITIZE})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED)
# NLopt's C++ library (Debian libnlopt-cxx-dev: lib/<arch>/cmake/nlopt_cxx/NLoptConfig.cmake,
# target NLopt::nlopt_cxx) for the calibration's optimisations (GP hyperparameters, MAP,
# baselines). Looked up in its own folder: the C library's cmake/nlopt/ has the same file name.
find_path(FT4DEM_NLOPT_CXX_CONFIG_DIR NLoptConfig.cmake
  PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx lib/cmake/nlopt_cxx lib64/cmake/nlopt_cxx)
find_package(NLopt_cxx 2.7 CONFIG REQUIRED NAMES NLopt PATHS ${FT4DEM_NLOPT_CXX_CONFIG_DIR} NO_DEFAULT_PATH)
if(NOT TARGET NLopt::nlopt_cxx)
  message(FATAL_ERROR "NLopt's C++ library (target NLopt::nlopt_cxx) not found: install libnlopt-cxx-dev")
endif()
if(FT4DEM_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(STATUS "MPI not found: building without the MPI study runner")
    set(FT4DEM_WITH_MPI OFF)
  endif()
endif()

# Warnings for our own code only (dependencies are SYSTEM includes).
add_library(ft4dem_warnings INTERFACE)
target_compile_options(ft4dem_warnings INTERFACE -Wall -Wextra -Wpedantic)

# One static library per part of the system; each src/<part>/CMakeLists.txt defines ft4dem_<part>.
# Dependencies run one way: cli -> ft4, calibrate, report -> doe, analysis; ft4 -> dem -> io -> core.
foreach(part core io dem ft4 doe analysis calibrate report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${part}/CMakeLists.txt)
    add_subdirectory(src/${part})
  endif()
endforeach()
add_subdirectory(src/cli)

if(FT4DEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FT4DEM_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
