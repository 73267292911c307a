# cmake --install build --prefix P: the quadtune binary (bin/), the libraries core, build_info
# (the revision stamp), sim, tuner, identify (tuner/identify/), pareto, io, sweep and session
# (lib/) with their headers as they are included
# ("core/gains.h", under include/quadtune/, so that generic folder names stay out of P/include),
# the Python module (python/CMakeLists.txt) and a CMake package, so that another project's
#   find_package(quadtune 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE quadtune::sim)
# compiles and links against them, their dependencies found by quadtuneConfig.cmake, which also
# checks that the machine runs the instruction level the libraries were built for.
# quadtune::deterministic carries the floating-point flags under which a user's own code computes
# the command's bits.
include(CMakePackageConfigHelpers)

set(quadtune_exported core build_info sim tuner identify pareto io sweep session)
foreach(library ${quadtune_exported})
  set_target_properties(quadtune_${library} PROPERTIES EXPORT_NAME ${library})
  add_library(quadtune::${library} ALIAS quadtune_${library})
endforeach()
set_target_properties(quadtune_deterministic PROPERTIES EXPORT_NAME deterministic)
add_library(quadtune::deterministic ALIAS quadtune_deterministic)
foreach(folder core sim tuner pareto io sweep session)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/
          DESTINATION ${QUADTUNE_INSTALL_INCLUDEDIR}/${folder}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(TARGETS quadtune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The plant presets as files to copy and edit (the binary has them compiled in).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/plants/ DESTINATION ${CMAKE_INSTALL_DATADIR}/quadtune/plants
        FILES_MATCHING PATTERN "*.ini")
list(TRANSFORM quadtune_exported PREPEND quadtune_ OUTPUT_VARIABLE quadtune_exported_targets)
install(TARGETS ${quadtune_exported_targets} quadtune_deterministic EXPORT quadtuneTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT quadtuneTargets NAMESPACE quadtune:: DESTINATION ${QUADTUNE_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/quadtuneConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/quadtuneConfig.cmake
                              INSTALL_DESTINATION ${QUADTUNE_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/quadtuneConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/quadtuneConfig.cmake
              ${PROJECT_BINARY_DIR}/quadtuneConfigVersion.cmake
        DESTINATION ${QUADTUNE_INSTALL_CMAKEDIR})
