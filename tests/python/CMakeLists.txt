# pytest (python3-pytest) on the Python module, with the Python it was built for. One
# CTest entry per file, so that CTest runs them side by side.
if(NOT TARGET bt_python)
  return()
endif()
set(BT_PYTEST_ENV
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "PYTHONDONTWRITEBYTECODE=1"
    "BT_BIN=$<TARGET_FILE:beamtire_cli>"
    "BT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "BT_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "BT_CMAKE=${CMAKE_COMMAND}"
    "BT_CXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
foreach(name hub scenario magic_formula install examples)
  add_test(NAME python.${name}
           COMMAND ${BT_PYTHON3} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${BT_PYTEST_ENV}")
endforeach()
# The consumer project compiles against the installed headers: give it time on 2 cores.
set_tests_properties(python.install PROPERTIES TIMEOUT 600)
