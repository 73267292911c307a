# The Python scripts, compiled into the binary so that an installed quadtune runs them too
# (cli/python_script.h): scripts/FILE as `const char* FUNCTION()`, declared in HEADER.
function(quadtune_embed_script file function header)
  file(READ ${PROJECT_SOURCE_DIR}/scripts/${file} SCRIPT_TEXT)
  set(SCRIPT_FILE ${file})
  set(SCRIPT_FUNCTION ${function})
  set(SCRIPT_HEADER ${header})
  configure_file(embedded_script.cc.in ${CMAKE_CURRENT_BINARY_DIR}/${function}.cc @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${PROJECT_SOURCE_DIR}/scripts/${file})
endfunction()
quadtune_embed_script(plot_front.py front_plot_script cli/front_plot.h)
quadtune_embed_script(report.py report_script cli/run_report.h)
quadtune_embed_script(report_page.py report_page_script cli/run_report.h)
quadtune_embed_script(identify_report.py identify_report_script cli/identify_report.h)
quadtune_embed_script(bench_python_evaluate.py bench_python_script cli/bench_python.h)

# Named INI files compiled in as a C++ table of {name, text} (VARIABLE, for configure_file):
# FOLDER/NAME.ini for each NAME, in order, each a raw string delimited by TAG.
function(quadtune_embed_ini variable folder tag)
  set(table "")
  foreach(name ${ARGN})
    file(READ ${PROJECT_SOURCE_DIR}/${folder}/${name}.ini text)
    string(APPEND table "      {\"${name}\", R\"${tag}(${text})${tag}\"},\n")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
                 ${PROJECT_SOURCE_DIR}/${folder}/${name}.ini)
  endforeach()
  set(${variable} "${table}" PARENT_SCOPE)
endfunction()

# The plant presets (plants/*.ini), compiled in for the same reason; the default first.
quadtune_embed_ini(QUADTUNE_PLANT_PRESETS plants quadtune_plant
                   crazys design crazyflie crazys-multibody)
configure_file(plant_presets.cc.in ${CMAKE_CURRENT_BINARY_DIR}/plant_presets.cc @ONLY)
# The tune presets (presets/*.ini), likewise; the default first.
quadtune_embed_ini(QUADTUNE_TUNE_PRESETS presets quadtune_preset robust handout)
configure_file(tune_presets.cc.in ${CMAKE_CURRENT_BINARY_DIR}/tune_presets.cc @ONLY)

add_library(quadtune_cli
  ${CMAKE_CURRENT_BINARY_DIR}/front_plot_script.cc
  ${CMAKE_CURRENT_BINARY_DIR}/report_script.cc
  ${CMAKE_CURRENT_BINARY_DIR}/report_page_script.cc
  ${CMAKE_CURRENT_BINARY_DIR}/identify_report_script.cc
  ${CMAKE_CURRENT_BINARY_DIR}/bench_python_script.cc
  ${CMAKE_CURRENT_BINARY_DIR}/plant_presets.cc
  ${CMAKE_CURRENT_BINARY_DIR}/tune_presets.cc
  tune_preset.cc
  bench_command.cc
  bench_python.cc
  bench_report.cc
  commands.cc
  config_files.cc
  controller_options.cc
  cost_options.cc
  export_command.cc
  flight_json.cc
  flight_options.cc
  flight_reference.cc
  flight_setup.cc
  front_plot.cc
  front_table.cc
  gain_options.cc
  gains_export.cc
  identify_command.cc
  identify_job.cc
  identify_report.cc
  json.cc
  option_errors.cc
  option_parsing.cc
  option_values.cc
  run_folder.cc
  run_lock.cc
  run_session.cc
  tune_recorder.cc
  tune_summary.cc
  structure_options.cc
  optbench_command.cc
  pareto_command.cc
  pareto_job.cc
  pareto_outputs.cc
  pareto_pick.cc
  pareto_run.cc
  plant_file.cc
  python_script.cc
  report_command.cc
  run_report.cc
  scenario_options.cc
  simulate_command.cc
  stop_signal.cc
  sweep_command.cc
  sweep_grid.cc
  sweep_job.cc
  sweep_table.cc
  tune_command.cc
  tune_job.cc
  tune_outputs.cc
  tune_report.cc
  tune_validation.cc
)
# The bench times the Python package of this build tree (python/CMakeLists.txt puts it there).
set_source_files_properties(bench_python.cc PROPERTIES COMPILE_DEFINITIONS
  "QUADTUNE_PYTHON_PACKAGE_PARENT=\"${PROJECT_BINARY_DIR}/python\"")
target_link_libraries(quadtune_cli PUBLIC quadtune_build_info quadtune_bench quadtune_pareto quadtune_tuner quadtune_identify quadtune_sim
                      Boost::program_options
                      OpenMP::OpenMP_CXX)

add_executable(quadtune main.cc)
target_link_libraries(quadtune PRIVATE quadtune_cli)
if(quadtune_build_mpi)
  target_link_libraries(quadtune PRIVATE quadtune_cluster)
  target_compile_definitions(quadtune PRIVATE QUADTUNE_WITH_MPI)
endif()
