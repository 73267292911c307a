cmake_minimum_required(VERSION 3.22)
project(quadtune VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: the simulator is the product and is slow without optimisation.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Determinism: results must not depend on whether the compiler fuses a*b+c into one FMA, which
# differs between scalar and vector code and between target ISAs. Never -ffast-math.
# -fno-math-errno only drops errno updates, so that sqrt and floor compile to vector instructions.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno)

# One fixed instruction set for every build, so that one source gives one instruction stream and
# so the same bits on every machine that runs it. x86-64-v3 (AVX2, 2013 and later) lets a batch
# of rollouts run four lanes per instruction; set QUADTUNE_ARCH to retarget (e.g. x86-64 for old
# machines, or "" for the compiler's default).
set(QUADTUNE_ARCH "x86-64-v3" CACHE STRING "Target for -march (empty: compiler default)")
if(QUADTUNE_ARCH)
  add_compile_options(-march=${QUADTUNE_ARCH})
endif()
# No FMA instructions at all: GCC 12's SLP vectoriser emits vfmsubadd for a*b -/+ c*d pairs
# despite -ffp-contract=off, which made a lone rollout differ in the last bit from the same
# rollout in a batch (tests/batch_rollout_test.cc caught it).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-mno-fma)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# Executables land at build/ so the README's commands are short.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(tuner)
add_subdirectory(bench)
add_subdirectory(cli)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
