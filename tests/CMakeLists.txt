find_package(GTest REQUIRED)
include(GoogleTest)

set(QUADTUNE_TEST_TMPDIR ${CMAKE_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${QUADTUNE_TEST_TMPDIR})

# quadtune_test(NAME [SLOW FILTER] LIBRARIES...): tests/NAME.cc against the libraries; the tests
# that match the gtest filter FILTER get the label "slow", which `ctest -LE slow` leaves out.
function(quadtune_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "SLOW" "")
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # A temporary folder per build tree: tests that write under fixed names there cannot collide
  # with the tests of another build of the same checkout running at the same time.
  if(arg_SLOW)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${arg_SLOW}"
                         PROPERTIES ENVIRONMENT "TMPDIR=${QUADTUNE_TEST_TMPDIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${arg_SLOW}"
                         PROPERTIES ENVIRONMENT "TMPDIR=${QUADTUNE_TEST_TMPDIR}" LABELS slow)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "TMPDIR=${QUADTUNE_TEST_TMPDIR}")
  endif()
endfunction()

quadtune_test(vehicle_test quadtune_core)
quadtune_test(atomic_file_test quadtune_core)
quadtune_test(mixer_test quadtune_core)
quadtune_test(desaturation_test quadtune_core)
quadtune_test(controller_structure_test quadtune_sim)
quadtune_test(trajectory_test quadtune_core)
quadtune_test(trajectory_spec_test quadtune_core)
quadtune_test(design_plant_test quadtune_sim)
quadtune_test(crazys_plant_test quadtune_sim)
quadtune_test(smc_controller_test quadtune_sim)
quadtune_test(controllers_test quadtune_sim)
quadtune_test(rollout_test quadtune_sim)
quadtune_test(metrics_test quadtune_sim)
quadtune_test(cli_test)
target_compile_definitions(cli_test PRIVATE QUADTUNE_BINARY="$<TARGET_FILE:quadtune>")
add_dependencies(cli_test quadtune)
include(tuner_tests.cmake)
quadtune_test(cost_test quadtune_tuner)
quadtune_test(scenario_set_test quadtune_tuner)
quadtune_test(search_space_test quadtune_tuner)
quadtune_test(tune_test quadtune_io)
quadtune_test(lane_math_test quadtune_core)
quadtune_test(sweep_test quadtune_sweep)
quadtune_test(tune_report_test quadtune_app)
target_compile_definitions(sweep_test PRIVATE QUADTUNE_BINARY="$<TARGET_FILE:quadtune>")
add_dependencies(sweep_test quadtune)
quadtune_test(batch_rollout_test quadtune_sim)
quadtune_test(rollout_allocation_test quadtune_sim)
# Bad input, faults, interrupts and resume (issue 5).
foreach(binary_test cli_errors_test resume_test validation_test identify_cli_test)
  quadtune_test(${binary_test})
  target_compile_definitions(${binary_test} PRIVATE QUADTUNE_BINARY="$<TARGET_FILE:quadtune>")
  add_dependencies(${binary_test} quadtune)
endforeach()
quadtune_test(run_lock_test quadtune_session)
target_compile_definitions(run_lock_test PRIVATE QUADTUNE_BINARY="$<TARGET_FILE:quadtune>")
add_dependencies(run_lock_test quadtune)
quadtune_test(config_fuzz_test quadtune_io)
quadtune_test(structure_options_test quadtune_io)
quadtune_test(plant_file_test quadtune_io)
quadtune_test(columns_test quadtune_io)
target_compile_definitions(columns_test PRIVATE QUADTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(plant_file_test PRIVATE QUADTUNE_BINARY="$<TARGET_FILE:quadtune>")
add_dependencies(plant_file_test quadtune)
# The crazyflie preset against RotorPy's Crazyflie: figures stored in tests/data (written by
# tests/data/rotorpy_crosscheck.py, which the test does not run).
quadtune_test(rotorpy_crosscheck_test quadtune_io)
target_compile_definitions(rotorpy_crosscheck_test
                           PRIVATE QUADTUNE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The sensor-noise coverage: six fits of seven parameters, the slowest of the identify tests.
quadtune_test(identify_test SLOW "Identify.StandardDeviationsCover*" quadtune_identify)
quadtune_test(rollout_faults_test quadtune_tuner)
quadtune_test(flight_runner_test quadtune_tuner)
quadtune_test(memory_test quadtune_io)
target_compile_definitions(memory_test PRIVATE QUADTUNE_BINARY="$<TARGET_FILE:quadtune>")
add_dependencies(memory_test quadtune)
quadtune_test(lane_random_test quadtune_sim)
quadtune_test(reference_design_test quadtune_bench)
quadtune_test(phase_split_test quadtune_bench)
# The seed's figures for any trace (scripts/plot_trace.py); skipped without matplotlib.
add_test(NAME PlotTrace.DrawsTheSeedsFiguresFromATraceAlone
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_trace_check.sh $<TARGET_FILE:quadtune>
                 ${PROJECT_SOURCE_DIR}/scripts/plot_trace.py)
set_tests_properties(PlotTrace.DrawsTheSeedsFiguresFromATraceAlone PROPERTIES SKIP_RETURN_CODE 77)
# The report.html of a tune and of a pareto run (tests/report_check.sh): the pages, then the pages
# in headless Chromium, whose screenshots stay in test-artefacts/report/; each skipped without
# matplotlib, the second without chromium.
foreach(mode page render)
  add_test(NAME Report.${mode}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_check.sh $<TARGET_FILE:quadtune> ${mode}
                   ${CMAKE_BINARY_DIR}/test-artefacts/report)
  set_tests_properties(Report.${mode} PROPERTIES SKIP_RETURN_CODE 77
                       ENVIRONMENT "TMPDIR=${QUADTUNE_TEST_TMPDIR}")
endforeach()
# The figures' layout: legends clear of the data, failing reference sets named as such in
# front.png, labelled log ticks; skipped without matplotlib.
add_test(NAME Plots.LegendsCoverNoDataAndFailingSetsSaySo
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_layout_check.py
                 $<TARGET_FILE:quadtune> ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(Plots.LegendsCoverNoDataAndFailingSetsSaySo PROPERTIES SKIP_RETURN_CODE 77)
# Every script a user runs answers --help and runs nothing; the studies rebuild only when asked.
if(Python3_Interpreter_FOUND)
  add_test(NAME scripts.help_and_no_rebuild
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts_check.sh ${PROJECT_SOURCE_DIR}
                   ${Python3_EXECUTABLE})
endif()
# No fused multiply-add anywhere in the simulator, whatever QUADTUNE_ARCH is; and the check finds
# the one a sample holds on purpose.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_OBJDUMP)
  foreach(target quadtune batch_rollout_test)
    add_test(NAME NoFusedMultiplyAdd.${target}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_fma_check.sh ${CMAKE_OBJDUMP}
                     $<TARGET_FILE:${target}>)
  endforeach()
  add_executable(fma_sample fma_sample.cc)
  target_compile_options(fma_sample PRIVATE -mfma -ffp-contract=fast)
  set_target_properties(fma_sample PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME NoFusedMultiplyAdd.FindsTheOneOfASample
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_fma_check.sh ${CMAKE_OBJDUMP}
                   $<TARGET_FILE:fma_sample>)
  set_tests_properties(NoFusedMultiplyAdd.FindsTheOneOfASample PROPERTIES
                       PASS_REGULAR_EXPRESSION "fma_sample: [1-9][0-9]* FMA instructions \\(vfn?m")
endif()

# Python's own readers (/usr/bin/python3, see the top CMakeLists.txt) and the C++ compiler read
# each export format back (-B: no __pycache__ in the source tree).
if(Python3_Interpreter_FOUND)
  add_test(NAME python.export COMMAND ${Python3_EXECUTABLE} -B -m unittest test_export
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.export PROPERTIES ENVIRONMENT
    "QUADTUNE_BINARY=$<TARGET_FILE:quadtune>;QUADTUNE_CXX=${CMAKE_CXX_COMPILER};QUADTUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The Python module against the binary, and the example that uses it (matplotlib), run from the
# build tree's package.
if(TARGET _quadtune)
  foreach(suite module controllers example problem tuner pareto)
    add_test(NAME python.${suite} COMMAND ${Python3_EXECUTABLE} -B -m unittest test_${suite}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${suite} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;QUADTUNE_BINARY=$<TARGET_FILE:quadtune>;QUADTUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()

# Install into a temporary prefix, then build and run a project of its own against it.
set(install_test_python)
if(TARGET _quadtune)
  set(install_test_python -DPYTHON=${Python3_EXECUTABLE} -DPYTHON_DIR=${QUADTUNE_PYTHON_INSTALL_DIR})
endif()
add_test(NAME install.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -DCONFIG=$<CONFIG>
                 -DCXX=${CMAKE_CXX_COMPILER} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 ${install_test_python} -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
# The pagmo2 layer of `quadtune pareto`.
quadtune_test(moo_search_test quadtune_pareto)
quadtune_test(gain_objectives_test quadtune_pareto)
quadtune_test(gain_search_test quadtune_pareto)
quadtune_test(pareto_test)
target_compile_definitions(pareto_test PRIVATE QUADTUNE_BINARY="$<TARGET_FILE:quadtune>")
add_dependencies(pareto_test quadtune)

if(TARGET quadtune_cluster)
  quadtune_test(flight_wire_test quadtune_cluster)
endif()
# Under mpirun: 2 ranks, and 3 on this machine's cores (uneven splits); skipped without MPI.
foreach(ranks 2 3)
  set(mpi_options)
  if(ranks GREATER 2)
    set(mpi_options --oversubscribe)
  endif()
  add_test(NAME mpi.identity_${ranks}_ranks
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_identity.sh $<TARGET_FILE:quadtune>
                   ${quadtune_build_mpi} "${MPIEXEC_EXECUTABLE}" ${ranks} ${mpi_options})
  set_tests_properties(mpi.identity_${ranks}_ranks PROPERTIES SKIP_RETURN_CODE 77
                       ENVIRONMENT "TMPDIR=${QUADTUNE_TEST_TMPDIR}")
endforeach()
add_test(NAME mpi.signals_and_a_dead_rank
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_signals.sh $<TARGET_FILE:quadtune>
                 ${quadtune_build_mpi} "${MPIEXEC_EXECUTABLE}")
set_tests_properties(mpi.signals_and_a_dead_rank PROPERTIES SKIP_RETURN_CODE 77
                     ENVIRONMENT "TMPDIR=${QUADTUNE_TEST_TMPDIR}")

# Every example of the README and of docs/, run in the order written on small budgets
# (tests/docs_examples.py), a test per page.
if(Python3_Interpreter_FOUND)
  set(docs_without)
  if(NOT quadtune_build_mpi)
    list(APPEND docs_without mpi)
  endif()
  if(NOT TARGET _quadtune)
    list(APPEND docs_without python)
  endif()
  list(JOIN docs_without "," docs_without)
  set(docs_run ${Python3_EXECUTABLE} -B ${CMAKE_CURRENT_SOURCE_DIR}/docs_examples.py
                --repo ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR}
                --binary $<TARGET_FILE:quadtune> --without=${docs_without})
  set(docs_quick_start ${CMAKE_CURRENT_BINARY_DIR}/docs_examples/quick_start)
  # The quick start's tune, once, for every page but the README (which runs its own).
  add_test(NAME docs.quick_start COMMAND ${docs_run} --scratch ${docs_quick_start} quick-start)
  set_tests_properties(docs.quick_start PROPERTIES FIXTURES_SETUP docs_quick_start)
  file(GLOB docs_pages CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/docs/*.md)
  foreach(page README.md ${docs_pages})
    get_filename_component(name ${page} NAME_WE)
    add_test(NAME docs.${name}
             COMMAND ${docs_run} --quick-start ${docs_quick_start}
                     --scratch ${CMAKE_CURRENT_BINARY_DIR}/docs_examples/${name} ${page})
    set_tests_properties(docs.${name} PROPERTIES FIXTURES_REQUIRED docs_quick_start)
  endforeach()
endif()

# bench/records/report.md is what scripts/bench_report.py renders from the records.
if(Python3_Interpreter_FOUND)
  add_test(NAME scripts.bench_report_is_current
           COMMAND ${Python3_EXECUTABLE} -B
                   ${PROJECT_SOURCE_DIR}/tests/bench_report_check.py ${PROJECT_SOURCE_DIR})
endif()

# No library includes a folder above it (tests/layering_check.py): the front ends stay on top.
if(Python3_Interpreter_FOUND)
  add_test(NAME scripts.layering
           COMMAND ${Python3_EXECUTABLE} -B ${PROJECT_SOURCE_DIR}/tests/layering_check.py
                   ${PROJECT_SOURCE_DIR})
endif()

# docs/options/*.md, which each command's page carries as its Options section, are what the
# commands' --help renders (scripts/options_reference.py); the pages' copies are checked by
# docs.* (tests/docs_examples.py).
if(Python3_Interpreter_FOUND)
  add_test(NAME scripts.options_reference_is_current
           COMMAND ${Python3_EXECUTABLE} -B ${PROJECT_SOURCE_DIR}/scripts/options_reference.py
                   $<TARGET_FILE:quadtune> --check)
endif()

# quadtune as another project's subproject (tests/subproject): configured, not built.
add_test(NAME cmake.subproject
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/subproject
                 -B ${CMAKE_CURRENT_BINARY_DIR}/subproject_build
                 -DQUADTUNE_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DQUADTUNE_PYTHON=OFF
                 -DQUADTUNE_MPI=OFF -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
set_tests_properties(cmake.subproject PROPERTIES
                     PASS_REGULAR_EXPRESSION "quadtune as a subproject: the parent's build type")
