# quadtune::io: what a user gives and what quadtune writes, shared by every front end. The
# options and their config files (Boost.Program_options), checked values and one-line usage
# errors; plant, gains, preset and structure files; the jobs the tune options describe; JSON,
# the tune's history and the gains exports.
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

add_library(quadtune_io
  ${CMAKE_CURRENT_BINARY_DIR}/plant_presets.cc
  ${CMAKE_CURRENT_BINARY_DIR}/tune_presets.cc
  columns.cc
  config_files.cc
  controller_options.cc
  cost_options.cc
  flight_json.cc
  flight_options.cc
  flight_reference.cc
  flight_setup.cc
  gain_options.cc
  gains_export.cc
  json.cc
  option_errors.cc
  option_parsing.cc
  option_values.cc
  plant_file.cc
  scenario_options.cc
  structure_options.cc
  tune_job.cc
  tune_outputs.cc
  tune_preset.cc
)
target_link_libraries(quadtune_io PUBLIC quadtune_tuner quadtune_sim quadtune_build_info
                      Boost::program_options OpenMP::OpenMP_CXX)
