# troupe_engine: the in-process trial library as a Python extension module
# (pybind11, Debian's pybind11-dev; the module is built against Debian's Python,
# the one the project's .venv runs). It lands in build/python/, which
# tools/troupe puts on the venv's path (docs/PYTHON.md, "In process").
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)
# NO_EXTRAS: no link-time optimisation (the libraries it links are not built for it) and no stripping.
pybind11_add_module(troupe_engine NO_EXTRAS engine_module.cpp)
target_link_libraries(troupe_engine PRIVATE troupe::runner troupe::trial_picture)
set_target_properties(troupe_engine PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
