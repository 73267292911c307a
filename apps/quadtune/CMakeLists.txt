# The quadtune command: main.cc and one file per command (parse its options into a job, run it,
# print the report), built as quadtune_app, which the Python module links for the commands it
# runs in-process, and the executable.
# The Python scripts, compiled into the binary so that an installed quadtune runs them too
# (apps/quadtune/python_script.h): scripts/FILE as `const char* FUNCTION()`, declared in HEADER.
function(quadtune_embed_script file function header)
  file(READ ${PROJECT_SOURCE_DIR}/scripts/${file} SCRIPT_TEXT)
  set(SCRIPT_FILE ${file})
  set(SCRIPT_FUNCTION ${function})
  set(SCRIPT_HEADER ${header})
  configure_file(embedded_script.cc.in ${CMAKE_CURRENT_BINARY_DIR}/${function}.cc @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${PROJECT_SOURCE_DIR}/scripts/${file})
endfunction()
quadtune_embed_script(plot_front.py front_plot_script apps/quadtune/front_plot.h)
quadtune_embed_script(report.py report_script apps/quadtune/run_report.h)
quadtune_embed_script(report_page.py report_page_script apps/quadtune/run_report.h)
quadtune_embed_script(identify_report.py identify_report_script apps/quadtune/identify_report.h)
quadtune_embed_script(bench_python_evaluate.py bench_python_script apps/quadtune/bench_python.h)

add_library(quadtune_app
  ${CMAKE_CURRENT_BINARY_DIR}/front_plot_script.cc
  ${CMAKE_CURRENT_BINARY_DIR}/report_script.cc
  ${CMAKE_CURRENT_BINARY_DIR}/report_page_script.cc
  ${CMAKE_CURRENT_BINARY_DIR}/identify_report_script.cc
  ${CMAKE_CURRENT_BINARY_DIR}/bench_python_script.cc
  bench_command.cc
  bench_python.cc
  bench_report.cc
  commands.cc
  export_command.cc
  front_plot.cc
  front_table.cc
  identify_command.cc
  identify_job.cc
  identify_report.cc
  optbench_command.cc
  pareto_command.cc
  pareto_job.cc
  pareto_outputs.cc
  pareto_pick.cc
  pareto_run.cc
  python_script.cc
  report_command.cc
  run_report.cc
  simulate_command.cc
  sweep_command.cc
  sweep_job.cc
  tune_command.cc
  tune_recorder.cc
  tune_report.cc
  tune_summary.cc
)
# The bench times the Python package of this build tree (python/CMakeLists.txt puts it there).
set_source_files_properties(bench_python.cc PROPERTIES COMPILE_DEFINITIONS
  "QUADTUNE_PYTHON_PACKAGE_PARENT=\"${PROJECT_BINARY_DIR}/python\"")
target_link_libraries(quadtune_app PUBLIC quadtune_session quadtune_sweep quadtune_io quadtune_bench
                      quadtune_pareto quadtune_identify quadtune_build_info)

add_executable(quadtune main.cc)
target_link_libraries(quadtune PRIVATE quadtune_app)
if(quadtune_build_mpi)
  target_link_libraries(quadtune PRIVATE quadtune_cluster)
  target_compile_definitions(quadtune PRIVATE QUADTUNE_WITH_MPI)
endif()
