add_library(quadtune_bench
  phase_split.cc
  reference_design_flight.cc
  throughput.cc
)
target_link_libraries(quadtune_bench PUBLIC quadtune_tuner quadtune_sim)

# Google Benchmark microbenchmarks of the hot paths: build/bench/quadtune_benchmarks.
find_package(benchmark REQUIRED)
add_executable(quadtune_benchmarks micro_benchmarks.cc)
target_link_libraries(quadtune_benchmarks PRIVATE quadtune_bench benchmark::benchmark)
set_target_properties(quadtune_benchmarks PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
