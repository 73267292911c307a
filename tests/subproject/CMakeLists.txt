# A project that builds quadtune as a subproject (add_subdirectory): its build type stands, and
# quadtune builds no tests and no Google Benchmark target unless asked, so a parent needs neither
# GoogleTest nor Google Benchmark. Configured (not built) by the test cmake.subproject.
cmake_minimum_required(VERSION 3.22)
project(quadtune_parent LANGUAGES CXX)
# No build type: the parent's choice, which quadtune must leave as it is.
add_subdirectory(${QUADTUNE_SOURCE_DIR} quadtune)
if(CMAKE_BUILD_TYPE)
  message(FATAL_ERROR "quadtune set the parent's build type to '${CMAKE_BUILD_TYPE}'")
endif()
foreach(target quadtune_core quadtune_sim quadtune_tuner quadtune_identify quadtune_pareto quadtune)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "no target ${target}")
  endif()
endforeach()
if(TARGET quadtune_benchmarks OR TARGET vehicle_test)
  message(FATAL_ERROR "quadtune built its tests or benchmarks as a subproject")
endif()
get_directory_property(parent_options COMPILE_OPTIONS)
if(parent_options)
  message(FATAL_ERROR "quadtune set the parent's compile options: ${parent_options}")
endif()
message(STATUS "quadtune as a subproject: the parent's build type, no tests, no flags")
