add_library(quadtune_bench
  controller_rollouts.cc
  phase_split.cc
  reference_design_flight.cc
  throughput.cc
)
target_link_libraries(quadtune_bench PUBLIC quadtune_tuner quadtune_sim)

# The reference flight once more, compiled as a straightforward build would: -O3 -march=native,
# which turns FMA contraction, the auto-vectoriser and errno back on (later flags win). Only
# this object may hold FMA instructions (tests/no_fma_check.sh skips its functions).
add_library(quadtune_reference_native OBJECT reference_design_flight.cc)
target_include_directories(quadtune_reference_native PRIVATE ${PROJECT_SOURCE_DIR})
# Not the project's flags (quadtune_build_flags), which would override these; its Eigen as the
# project's, for the types it shares with the rest of the bench.
target_link_libraries(quadtune_reference_native PRIVATE Eigen3::Eigen fmt::fmt)
target_compile_definitions(quadtune_reference_native PRIVATE EIGEN_DONT_VECTORIZE)
target_compile_features(quadtune_reference_native PRIVATE cxx_std_20)
target_compile_definitions(quadtune_reference_native
                           PRIVATE QUADTUNE_REFERENCE_NAMESPACE=reference_native)
target_compile_options(quadtune_reference_native PRIVATE -O3 -Wall -Wextra -Wno-psabi)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_options(quadtune_reference_native PRIVATE -march=native -mfma -ffp-contract=fast
                                                           -ftree-vectorize -fmath-errno)
endif()
target_sources(quadtune_bench PRIVATE $<TARGET_OBJECTS:quadtune_reference_native>)

# Google Benchmark microbenchmarks of the hot paths: build/bench/quadtune_benchmarks
# (QUADTUNE_BUILD_BENCHMARKS).
if(QUADTUNE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(quadtune_benchmarks micro_benchmarks.cc)
  target_link_libraries(quadtune_benchmarks PRIVATE quadtune_bench benchmark::benchmark)
  set_target_properties(quadtune_benchmarks PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endif()
