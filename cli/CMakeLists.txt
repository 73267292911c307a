add_library(quadtune_cli
  bench_command.cc
  commands.cc
  cost_options.cc
  export_command.cc
  flight_options.cc
  gains_export.cc
  json.cc
  option_parsing.cc
  run_folder.cc
  optbench_command.cc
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
target_link_libraries(quadtune_cli PUBLIC quadtune_build_info quadtune_bench quadtune_tuner quadtune_sim
                      Boost::program_options
                      OpenMP::OpenMP_CXX)

add_executable(quadtune main.cc)
target_link_libraries(quadtune PRIVATE quadtune_cli)
