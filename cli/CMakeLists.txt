# front.png's script, compiled into the binary so that an installed quadtune draws it too.
file(READ ${PROJECT_SOURCE_DIR}/scripts/plot_front.py PLOT_FRONT_PY)
configure_file(front_plot_script.cc.in ${CMAKE_CURRENT_BINARY_DIR}/front_plot_script.cc @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/scripts/plot_front.py)

add_library(quadtune_cli
  ${CMAKE_CURRENT_BINARY_DIR}/front_plot_script.cc
  bench_command.cc
  commands.cc
  controller_options.cc
  cost_options.cc
  export_command.cc
  flight_options.cc
  front_plot.cc
  gains_export.cc
  json.cc
  option_parsing.cc
  run_folder.cc
  optbench_command.cc
  pareto_command.cc
  pareto_job.cc
  pareto_outputs.cc
  pareto_pick.cc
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
target_link_libraries(quadtune_cli PUBLIC quadtune_build_info quadtune_bench quadtune_pareto quadtune_tuner quadtune_sim
                      Boost::program_options
                      OpenMP::OpenMP_CXX)

add_executable(quadtune main.cc)
target_link_libraries(quadtune PRIVATE quadtune_cli)
