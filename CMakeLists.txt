cmake_minimum_required(VERSION 3.22)
project(quadtune VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise, when quadtune is the project being built (as a subproject the
# including project's build type stands): the simulator is the product and is slow without
# optimisation.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(QUADTUNE_BUILD_TESTS "Build the tests (GoogleTest)" ${PROJECT_IS_TOP_LEVEL})
option(QUADTUNE_BUILD_BENCHMARKS "Build the Google Benchmark target" ${PROJECT_IS_TOP_LEVEL})

set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The flags of quadtune's own targets, linked by quadtune_core for the build tree only (a
# BUILD_INTERFACE), so that every target that links a library of the project compiles with them
# and no project that uses the installed package or includes this one does (cmake/install.cmake
# says what the package requires of its users instead).
add_library(quadtune_build_flags INTERFACE)
# Determinism: results must not depend on whether the compiler fuses a*b+c into one FMA, which
# differs between scalar and vector code and between target ISAs. Never -ffast-math.
# -fno-math-errno only drops errno updates, so that sqrt and floor compile to vector instructions.
target_compile_options(quadtune_build_flags INTERFACE -Wall -Wextra -Wpedantic -ffp-contract=off
                                                      -fno-math-errno)
set(QUADTUNE_DETERMINISM_FLAGS -ffp-contract=off)  # quadtune::deterministic, for users' code.
# Eight-lane values (64-byte vectors) are passed in registers only with AVX-512; GCC notes that
# the calling convention differs between builds with and without it. Every unit of a build uses
# the same -march, so the note does not apply.
target_compile_options(quadtune_build_flags INTERFACE -Wno-psabi)

# Instruction set. "auto" (the default) takes the build machine's best x86-64 level: x86-64-v4
# (AVX-512) where the CPU has it, for its 32 vector registers, which hold a batch's state that
# spills to memory with AVX2's 16; else x86-64-v3 (AVX2, four lanes per instruction); else the
# compiler's default (also on other processors). Set QUADTUNE_ARCH=x86-64-v3 for a binary that
# runs on any AVX2 machine, or "" for the compiler's default. Every level computes the same bits
# (with GCC): no FMA and no auto-vectoriser (below), and Eigen's own SIMD is off, so that its
# reductions do not follow the vector width (tests/no_fma_check.sh; README, Build options).
set(QUADTUNE_ARCH "auto" CACHE STRING "Target for -march: auto, a level such as x86-64-v3, or empty")
if(QUADTUNE_ARCH STREQUAL "auto")
  set(QUADTUNE_ARCH "")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT CMAKE_CROSSCOMPILING)
    try_run(level_run level_compiled ${CMAKE_BINARY_DIR}/x86_64_level
            ${PROJECT_SOURCE_DIR}/cmake/x86_64_level.cc RUN_OUTPUT_VARIABLE level)
    if(level_compiled AND level_run EQUAL 0)
      string(STRIP "${level}" QUADTUNE_ARCH)
    endif()
  endif()
  message(STATUS "quadtune: -march=${QUADTUNE_ARCH} (QUADTUNE_ARCH=auto)")
endif()
if(QUADTUNE_ARCH)
  target_compile_options(quadtune_build_flags INTERFACE -march=${QUADTUNE_ARCH})
endif()
# No FMA instructions at all, and no auto-vectoriser: GCC's SLP vectoriser emits fused
# vfmaddsub/vfmsubadd for a*b -/+ c*d pairs despite -ffp-contract=off (with AVX-512 even under
# -mno-fma), so that a lone rollout and the same rollout in a batch would differ in the last bit.
# The lane code is vectorised by hand. tests/no_fma_check.sh checks the binary.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_options(quadtune_build_flags INTERFACE -mno-fma -fno-tree-vectorize)
  list(APPEND QUADTUNE_DETERMINISM_FLAGS -mno-fma -fno-tree-vectorize)
  # Copies of lane arrays (a state, a trig table) in moves of the lane vector's width, the
  # width they were stored in: a 64-byte load of two fresh 32-byte stores (or a 32-byte load of
  # half a 64-byte store) cannot be forwarded and waits for the cache. Batches are eight lanes
  # (64 bytes) with AVX-512, four (32) without (sim/rollout.h). Speed only; the bits are the same.
  include(CheckCXXCompilerFlag)
  include(CheckCXXSourceCompiles)
  if(QUADTUNE_ARCH)
    set(CMAKE_REQUIRED_FLAGS "-march=${QUADTUNE_ARCH}")
  endif()
  string(MAKE_C_IDENTIFIER "QUADTUNE_AVX512_${QUADTUNE_ARCH}" avx512_check)  # One per level.
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main() {}"
                            ${avx512_check})
  unset(CMAKE_REQUIRED_FLAGS)
  if(${avx512_check})
    set(lane_bits 512)
  else()
    set(lane_bits 256)
  endif()
  check_cxx_compiler_flag("-mmove-max=${lane_bits} -mstore-max=${lane_bits}"
                          QUADTUNE_HAS_MOVE_MAX_${lane_bits})
  if(QUADTUNE_HAS_MOVE_MAX_${lane_bits})
    target_compile_options(quadtune_build_flags INTERFACE -mmove-max=${lane_bits}
                                                          -mstore-max=${lane_bits})
  endif()
endif()
target_compile_definitions(quadtune_build_flags INTERFACE EIGEN_DONT_VECTORIZE)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)  # std::thread, in the refinement's lockstep runs.
# pagmo2 (Debian libpagmo-dev, scripts/setup.sh) runs `quadtune pareto`: required, like NLopt and
# Ceres, so that every build has every command the README, the tests and the Python module name.
# Only the pareto/ library links it.
find_package(Pagmo 2.18 REQUIRED)

# Python runs the tests of the exports, the module and the examples. Debian's /usr/bin/python3
# first when it is there: Debian installs numpy, matplotlib and PyYAML (scripts/setup.sh) for that
# interpreter only, while a python3 earlier on PATH (pyenv, a virtualenv) may lack them, and the
# module must be built for the interpreter that imports it. Set Python3_EXECUTABLE for another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter")
endif()
find_package(Python3 COMPONENTS Interpreter OPTIONAL_COMPONENTS Development.Module)

# The Python module (python/): ON, OFF, or AUTO (the default): built when pybind11 and Python's
# development files are found.
# An ON/OFF/AUTO cache option: its upper-cased value in `out`, or an error naming the option.
function(quadtune_choice option help out)
  set(${option} "AUTO" CACHE STRING "${help}: ON, OFF or AUTO")
  set_property(CACHE ${option} PROPERTY STRINGS ON OFF AUTO)
  string(TOUPPER "${${option}}" choice)
  if(NOT choice MATCHES "^(ON|OFF|AUTO|TRUE|FALSE|YES|NO|1|0)$")
    message(FATAL_ERROR "${option}=${${option}}: must be ON, OFF or AUTO")
  endif()
  set(${out} ${choice} PARENT_SCOPE)
endfunction()
quadtune_choice(QUADTUNE_PYTHON "Build the Python module" quadtune_python_choice)
set(quadtune_build_python OFF)
if(quadtune_python_choice STREQUAL "AUTO" OR quadtune_python_choice)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND AND Python3_Development.Module_FOUND)
    set(quadtune_build_python ON)
  elseif(quadtune_python_choice STREQUAL "AUTO")
    message(STATUS "quadtune: no Python module (QUADTUNE_PYTHON=AUTO; needs pybind11-dev and "
                   "python3-dev)")
  else()
    message(FATAL_ERROR "QUADTUNE_PYTHON=${QUADTUNE_PYTHON}: the Python module needs pybind11 "
                        "(pybind11-dev) and Python's development files (python3-dev)")
  endif()
endif()
# The module is a shared library that links the static libraries, so they are position
# independent; without semantic interposition (meaningless for static libraries) GCC inlines and
# calls their functions as it would without -fPIC.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-fno-semantic-interposition QUADTUNE_HAS_NO_INTERPOSITION)
if(QUADTUNE_HAS_NO_INTERPOSITION)
  target_compile_options(quadtune_build_flags INTERFACE -fno-semantic-interposition)
endif()

# MPI (cluster/): ON, OFF, or AUTO (the default): built when an MPI is found (Debian's
# libopenmpi-dev, scripts/setup.sh). The binary runs alone without mpirun either way.
quadtune_choice(QUADTUNE_MPI "Spread batches over MPI ranks" quadtune_mpi_choice)
set(quadtune_build_mpi OFF)
if(quadtune_mpi_choice STREQUAL "AUTO" OR quadtune_mpi_choice)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(quadtune_build_mpi ON)
    message(STATUS "quadtune: MPI build (${MPIEXEC_EXECUTABLE})")
  elseif(quadtune_mpi_choice STREQUAL "AUTO")
    message(STATUS "quadtune: no MPI (QUADTUNE_MPI=AUTO; needs libopenmpi-dev)")
  else()
    message(FATAL_ERROR "QUADTUNE_MPI=${QUADTUNE_MPI}: no MPI found (install libopenmpi-dev)")
  endif()
endif()

include(GNUInstallDirs)
set(QUADTUNE_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/quadtune)
set(QUADTUNE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/quadtune)

# Executables land at build/ so the README's commands are short.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(tuner)
add_subdirectory(pareto)
add_subdirectory(bench)
if(quadtune_build_mpi)
  add_subdirectory(cluster)
endif()
add_subdirectory(io)
add_subdirectory(sweep)
add_subdirectory(session)
add_subdirectory(apps/quadtune)
if(quadtune_build_python)
  add_subdirectory(python)
endif()

include(cmake/install.cmake)

if(QUADTUNE_BUILD_TESTS)
  include(CTest)
  add_subdirectory(tests)
endif()
