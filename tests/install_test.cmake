# cmake --install into a fresh prefix, then a project of its own (examples/consumer) configured,
# built and run against it through find_package(quadtune): its flight of the published gains must
# be ok and give the installed binary's RMS position error and cost bit for bit (both print the
# shortest round-trip form). With PYTHON set, the installed Python module must give the same number too.
# Run by ctest: cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCXX=... [-DLAUNCHER=...]
#   [-DCONFIG=...] [-DPYTHON=... -DPYTHON_DIR=...] -P install_test.cmake
# No ';' in the arguments: a function's ARGN is a list.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "${what} failed (${code}):\n${out}\n${err}")
  endif()
  set(output "${out}" PARENT_SCOPE)
endfunction()

# The number after "key": in `text`.
function(number_of key text result)
  string(REGEX MATCH "\"${key}\": ([^,\n]+)" found "${text}")
  if(NOT found)
    message(FATAL_ERROR "no ${key} in:\n${text}")
  endif()
  set(${result} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
set(config_option)
if(CONFIG)
  set(config_option --config ${CONFIG})
endif()
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} ${config_option})

run("configuring the consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer
    -B ${WORK_DIR}/consumer -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
run("building the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run("the consumer's flight" ${WORK_DIR}/consumer/fly_published)
set(flown "${output}")
if(NOT flown MATCHES "\"status\": \"ok\"")
  message(FATAL_ERROR "the consumer's flight is not ok:\n${flown}")
endif()
run("the installed binary" ${prefix}/bin/quadtune simulate --json)
set(simulated "${output}")
foreach(key rms_position_error_m cost)
  number_of(${key} "${flown}" consumer)
  number_of(${key} "${simulated}" binary)
  if(NOT consumer STREQUAL binary)
    message(FATAL_ERROR "consumer's ${key} ${consumer} != installed binary's ${binary}")
  endif()
  message(STATUS "consumer and installed binary: ${key} ${consumer}")
endforeach()
number_of(rms_position_error_m "${simulated}" binary_rms)

if(PYTHON)
  run("the installed Python module" ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR}
      ${PYTHON} -B -c "import quadtune\nr = quadtune.simulate()\nprint(quadtune.__file__)\n\
print('\"rms_position_error_m\": ' + repr(r['rms_position_error_m']))")
  if(NOT output MATCHES "^${prefix}/${PYTHON_DIR}/quadtune/__init__.py")
    message(FATAL_ERROR "quadtune was not imported from the prefix:\n${output}")
  endif()
  number_of(rms_position_error_m "${output}" python_rms)
  if(NOT python_rms STREQUAL binary_rms)
    message(FATAL_ERROR "installed module's rms ${python_rms} != installed binary's ${binary_rms}")
  endif()
  message(STATUS "installed Python module: rms_position_error_m ${python_rms}")
endif()

# The package imposes no floating-point flags on its users (quadtune::deterministic holds them),
# only what its types are made of (Eigen without static alignment, the instruction level).
file(READ ${prefix}/lib/cmake/quadtune/quadtuneTargets.cmake targets)
foreach(flag -mno-fma -fno-tree-vectorize -ffp-contract=off)
  string(REGEX MATCH "set_target_properties\\(quadtune::core[^)]*${flag}" imposed "${targets}")
  if(imposed)
    message(FATAL_ERROR "quadtune::core imposes ${flag} on its users")
  endif()
endforeach()
foreach(library core sim tuner identify pareto deterministic)
  if(NOT targets MATCHES "add_library\\(quadtune::${library} ")
    message(FATAL_ERROR "the package does not export quadtune::${library}")
  endif()
endforeach()

# On a machine without the instruction level the libraries were built for, find_package fails
# with a message that says so (a CPU without AVX-512 or AVX2 stands in as a cpuinfo file).
file(STRINGS ${prefix}/lib/cmake/quadtune/quadtuneConfig.cmake arch_line REGEX "^set\\(quadtune_ARCH ")
if(arch_line MATCHES "x86-64-v[34]")
  file(WRITE ${WORK_DIR}/old_cpuinfo "processor\t: 0\nflags\t\t: fpu sse sse2 ssse3 sse4_1 sse4_2\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer
                          -B ${WORK_DIR}/consumer_old_cpu -DCMAKE_PREFIX_PATH=${prefix}
                          -Dquadtune_CPUINFO=${WORK_DIR}/old_cpuinfo -DCMAKE_CXX_COMPILER=${CXX}
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX REPLACE "[ \n]+" " " err "${err}")  # CMake wraps the message.
  if(code EQUAL 0 OR NOT err MATCHES "was built for x86-64-v[34] and this machine's CPU has no avx")
    message(FATAL_ERROR "find_package on a CPU without the build's level (${code}):\n${out}\n${err}")
  endif()
  message(STATUS "find_package refuses a CPU without ${arch_line}")
endif()

