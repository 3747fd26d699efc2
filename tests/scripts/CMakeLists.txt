# Tests of the Python scripts in scripts/. They need a Python 3 with matplotlib
# (Debian's python3-matplotlib, installed by scripts/install-deps.sh): the first of
# /usr/bin/python3 and the python3 on PATH that imports it.
set(BT_PYTHON3 "")
find_program(BT_PATH_PYTHON3 python3)
foreach(candidate /usr/bin/python3 ${BT_PATH_PYTHON3})
  if(NOT BT_PYTHON3 AND EXISTS ${candidate})
    execute_process(COMMAND ${candidate} -c "import matplotlib" RESULT_VARIABLE rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(BT_PYTHON3 ${candidate})
    endif()
  endif()
endforeach()
if(BT_PYTHON3)
  add_test(NAME scripts.plot_sweep
           COMMAND ${BT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/plot_sweep_test.py)
  add_test(NAME scripts.plot_results
           COMMAND ${BT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/plot_results_test.py)
else()
  message(WARNING "no python3 with matplotlib: scripts.plot_sweep, scripts.plot_results not added "
                  "(install python3-matplotlib)")
endif()

# scripts/check_function_size.py (standard library only): its own cases, then the rule
# that no function in engine/ and integrators/ is longer than 150 lines.
find_program(BT_SCRIPTS_PYTHON3 NAMES python3)
if(BT_SCRIPTS_PYTHON3)
  # No test reads a clock: speed is measured by the benchmarks only.
  add_test(NAME scripts.no_wall_clock
           COMMAND ${BT_SCRIPTS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/no_wall_clock_test.py)
  add_test(NAME scripts.check_function_size
           COMMAND ${BT_SCRIPTS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_function_size_test.py)
  add_test(NAME scripts.function_size_engine
           COMMAND ${BT_SCRIPTS_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_function_size.py
                   --max 150 ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/integrators)
endif()
