# A project of its own that uses an installed quadtune:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=P && cmake --build build-consumer
cmake_minimum_required(VERSION 3.22)
project(quadtune_consumer LANGUAGES CXX)

find_package(quadtune 0.1 REQUIRED)

add_executable(fly_published fly_published.cc)
target_compile_features(fly_published PRIVATE cxx_std_20)
# quadtune::sim flies; quadtune::tuner prices the flight as tune does (and links NLopt, Ceres and
# OpenMP through the package); quadtune::deterministic compiles this file's instances of the
# simulator's templates under the floating-point flags that give the command's bits; quadtune::io
# reads the shipped plant presets.
target_link_libraries(fly_published PRIVATE quadtune::sim quadtune::tuner quadtune::io
                                            quadtune::deterministic)
