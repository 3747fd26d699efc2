include(GoogleTest)

# bt_add_test(NAME [RUNS_PROGRAM] SOURCES... LIBS ...): one GoogleTest executable,
# discovered by CTest. RUNS_PROGRAM: the tests run `beamtire` (its path is
# BT_BEAMTIRE_EXE, read through bt::test::beamtire_exe() in tests/test_support.h).
function(bt_add_test name)
  cmake_parse_arguments(T "RUNS_PROGRAM" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE bt_options ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE BT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_RUNS_PROGRAM)
    target_compile_definitions(${name} PRIVATE BT_BEAMTIRE_EXE="$<TARGET_FILE:beamtire_cli>")
    add_dependencies(${name} beamtire_cli)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "BT_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# Tests mirror the source folders; each folder's CMakeLists lists its test files.
foreach(sub integrators engine terrain contact beamtire magicformula scripts docs python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# Fuzz targets (libFuzzer with BT_FUZZ=ON) and the replay of their kept inputs.
add_subdirectory(fuzz)
