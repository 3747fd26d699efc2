# Fuzz targets, one per parser (tests/fuzz/<name>_fuzz.cpp, listed in fuzz_targets.inc).
#  - BT_FUZZ=ON (clang, preset `asan`): bin/fuzz/fuzz_<name>, libFuzzer programs; CTest
#    runs each for BT_FUZZ_SECONDS through scripts/fuzz.sh (label `fuzz`), and replays
#    its regression inputs and seeds once.
#  - Otherwise: one program bin/fuzz_replay that runs the same entry points over the
#    kept regression inputs and the seeds, so the normal build's tests replay them too.
# Seeds: files of examples/ and small ones in seeds/<name>/; each target's list is
# written to fuzz/<name>.seeds in the build tree for scripts/fuzz.sh.
set(BT_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz target runs in the test command")

file(STRINGS fuzz_targets.inc bt_fuzz_lines REGEX "^BT_FUZZ_TARGET")
set(bt_fuzz_targets "")
foreach(line ${bt_fuzz_lines})
  string(REGEX REPLACE "BT_FUZZ_TARGET\\(([a-z_]+)\\)" "\\1" name "${line}")
  list(APPEND bt_fuzz_targets ${name})
endforeach()

set(ex ${PROJECT_SOURCE_DIR}/examples)
file(GLOB seeds_scenario ${ex}/*.toml)
list(FILTER seeds_scenario EXCLUDE REGEX "/sweep_[^/]*$")
file(GLOB seeds_sweep ${ex}/sweep_*.toml)
file(GLOB seeds_tir ${ex}/tir/*.tir)
set(seeds_tire_file ${ex}/thesis_205_60R15.tire)
set(seeds_mf_eval_csv ${ex}/mf_grid.csv)
set(seeds_mesh_obj ${ex}/geometry/rock.obj)
set(seeds_mesh_stl ${ex}/geometry/ramp.stl)
set(seeds_grid_asc ${ex}/rough_track.asc)

foreach(name ${bt_fuzz_targets})
  set(list ${seeds_${name}})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name})
    file(GLOB own ${CMAKE_CURRENT_SOURCE_DIR}/seeds/${name}/*)
    list(APPEND list ${own})
  endif()
  string(REPLACE ";" "\n" text "${list}")
  file(WRITE ${PROJECT_BINARY_DIR}/fuzz/${name}.seeds "${text}\n")
  set(bt_fuzz_seed_list_${name} ${list})
endforeach()

if(BT_FUZZ)
  # The harness helpers, compiled once for every target.
  add_library(bt_fuzz_support STATIC fuzz_support.cpp)
  target_link_libraries(bt_fuzz_support PUBLIC bt_options bt_engine)
  target_compile_definitions(bt_fuzz_support PRIVATE BT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(name ${bt_fuzz_targets})
    add_executable(fuzz_${name} ${name}_fuzz.cpp)
    target_link_libraries(fuzz_${name} PRIVATE bt_fuzz_support)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                  ${PROJECT_BINARY_DIR}/bin/fuzz)
    set(replay_args ${bt_fuzz_seed_list_${name}})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      file(GLOB reg ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
      list(APPEND replay_args ${reg})
    endif()
    # Input files as arguments: libFuzzer runs each once.
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_${name} ${replay_args})
    add_test(NAME fuzz_${name}
             COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh ${name} ${BT_FUZZ_SECONDS})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz ENVIRONMENT
                         "BT_FUZZ_BUILD=${PROJECT_BINARY_DIR}" TIMEOUT 600)
  endforeach()
else()
  set(sources replay_main.cpp fuzz_support.cpp)
  foreach(name ${bt_fuzz_targets})
    list(APPEND sources ${name}_fuzz.cpp)
    set_source_files_properties(${name}_fuzz.cpp PROPERTIES COMPILE_DEFINITIONS
                                "LLVMFuzzerTestOneInput=bt_fuzz_${name}")
  endforeach()
  add_executable(fuzz_replay ${sources})
  target_link_libraries(fuzz_replay PRIVATE bt_options bt_engine)
  target_compile_definitions(fuzz_replay PRIVATE BT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(fuzz_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  foreach(name ${bt_fuzz_targets})
    set(paths ${bt_fuzz_seed_list_${name}})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND paths ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay ${name} ${paths})
  endforeach()
endif()
