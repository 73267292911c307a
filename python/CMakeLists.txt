# The Python package `quadtune`: python/quadtune/__init__.py and its compiled half _quadtune, put
# together in build/python/quadtune, so that PYTHONPATH=build/python imports it from the build
# tree. The module links the libraries and the command functions (quadtune_app): fly, Problem,
# Tuner and Pareto call the library's flights, evaluator and searches, the other functions the
# commands' own.
set(QUADTUNE_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/quadtune)
# NO_EXTRAS: no link-time optimisation or stripping, so the module builds as the libraries do.
pybind11_add_module(_quadtune MODULE NO_EXTRAS module.cc command_call.cc fly.cc problem.cc
                    tuner.cc tune_arguments.cc pareto.cc pareto_arguments.cc gains_dict.cc)
target_link_libraries(_quadtune PRIVATE quadtune_app)
target_include_directories(_quadtune PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(_quadtune PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${QUADTUNE_PYTHON_PACKAGE_DIR})
configure_file(quadtune/__init__.py ${QUADTUNE_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)

# Installed as P/lib/pythonX.Y/site-packages/quadtune, the layout of Python's own prefix scheme:
# PYTHONPATH=P/lib/python3.11/site-packages imports it.
set(QUADTUNE_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where under the prefix the Python package goes")
install(TARGETS _quadtune LIBRARY DESTINATION ${QUADTUNE_PYTHON_INSTALL_DIR}/quadtune)
install(FILES quadtune/__init__.py DESTINATION ${QUADTUNE_PYTHON_INSTALL_DIR}/quadtune)
