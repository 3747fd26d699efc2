# The Python module `beamtire` (pybind11, NumPy arrays), built for BT_PYTHON3 (Debian's
# python3, where python3-numpy and python3-matplotlib install). Output:
# build/python/beamtire.cpython-*.so, so `PYTHONPATH=build/python` makes `import beamtire`
# work; `cmake --install` puts it under P/BT_PYTHON_INSTALL_DIR.
set(Python_EXECUTABLE ${BT_PYTHON3})
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation of the module (keeps its link short; the engine
# code is in the static libraries anyway).
pybind11_add_module(bt_python MODULE NO_EXTRAS
  module.cpp
  errors.cpp
  scenario_binding.cpp
  simulation_binding.cpp
  magic_formula_binding.cpp
  magic_formula_eval.cpp
)
target_link_libraries(bt_python PRIVATE bt_engine)
# The module is a shared object that links the static libraries: they need PIC (the
# programs, tests and benchmarks do not).
# -fno-semantic-interposition: the libraries are never interposed, so GCC may inline
# and call directly within them as it does without -fPIC.
foreach(lib bt_integrators bt_terrain bt_contact bt_beamtire bt_magicformula bt_mf_fit bt_engine)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()
set_target_properties(bt_python PROPERTIES OUTPUT_NAME beamtire
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)

# P/lib/python3.X/site-packages: the layout of a virtual environment or a --prefix
# install (Debian's own python3 looks in dist-packages only, so add it to PYTHONPATH).
set(BT_PYTHON_INSTALL_DIR
    lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages
    CACHE STRING "Where `cmake --install` puts the Python module, relative to the prefix")
install(TARGETS bt_python LIBRARY DESTINATION ${BT_PYTHON_INSTALL_DIR})
