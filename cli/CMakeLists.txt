# front.png's script, compiled into the binary so that an installed quadtune draws it too.
file(READ ${PROJECT_SOURCE_DIR}/scripts/plot_front.py PLOT_FRONT_PY)
configure_file(front_plot_script.cc.in ${CMAKE_CURRENT_BINARY_DIR}/front_plot_script.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/scripts/plot_front.py)

# The plant presets (plants/*.ini), compiled in for the same reason; the default first.
set(QUADTUNE_PLANT_PRESET_NAMES crazys design crazyflie crazys-multibody)
set(QUADTUNE_PLANT_PRESETS "")
foreach(preset ${QUADTUNE_PLANT_PRESET_NAMES})
  file(READ ${PROJECT_SOURCE_DIR}/plants/${preset}.ini preset_text)
  string(APPEND QUADTUNE_PLANT_PRESETS
         "      {\"${preset}\", R\"quadtune_plant(${preset_text})quadtune_plant\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${PROJECT_SOURCE_DIR}/plants/${preset}.ini)
endforeach()
configure_file(plant_presets.cc.in ${CMAKE_CURRENT_BINARY_DIR}/plant_presets.cc @ONLY)

# The tune presets (presets/*.ini), likewise; the default first.
set(QUADTUNE_TUNE_PRESET_NAMES robust handout)
set(QUADTUNE_TUNE_PRESETS "")
foreach(preset ${QUADTUNE_TUNE_PRESET_NAMES})
  file(READ ${PROJECT_SOURCE_DIR}/presets/${preset}.ini preset_text)
  string(APPEND QUADTUNE_TUNE_PRESETS
         "      {\"${preset}\", R\"quadtune_preset(${preset_text})quadtune_preset\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${PROJECT_SOURCE_DIR}/presets/${preset}.ini)
endforeach()
configure_file(tune_presets.cc.in ${CMAKE_CURRENT_BINARY_DIR}/tune_presets.cc @ONLY)

add_library(quadtune_cli
  ${CMAKE_CURRENT_BINARY_DIR}/front_plot_script.cc
  ${CMAKE_CURRENT_BINARY_DIR}/plant_presets.cc
  ${CMAKE_CURRENT_BINARY_DIR}/tune_presets.cc
  tune_preset.cc
  bench_command.cc
  commands.cc
  controller_options.cc
  cost_options.cc
  export_command.cc
  flight_options.cc
  front_plot.cc
  gains_export.cc
  identify_command.cc
  json.cc
  option_parsing.cc
  run_folder.cc
  run_lock.cc
  structure_options.cc
  optbench_command.cc
  pareto_command.cc
  pareto_job.cc
  pareto_outputs.cc
  pareto_pick.cc
  plant_file.cc
  scenario_options.cc
  simulate_command.cc
  stop_signal.cc
  sweep_command.cc
  sweep_grid.cc
  sweep_table.cc
  tune_command.cc
  tune_job.cc
  tune_outputs.cc
  tune_report.cc
  tune_validation.cc
)
target_link_libraries(quadtune_cli PUBLIC quadtune_build_info quadtune_bench quadtune_pareto quadtune_tuner quadtune_identify quadtune_sim
                      Boost::program_options
                      OpenMP::OpenMP_CXX)

add_executable(quadtune main.cc)
target_link_libraries(quadtune PRIVATE quadtune_cli)
if(quadtune_build_mpi)
  target_link_libraries(quadtune PRIVATE quadtune_cluster)
  target_compile_definitions(quadtune PRIVATE QUADTUNE_WITH_MPI)
endif()
