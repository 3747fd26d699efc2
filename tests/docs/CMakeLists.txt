# Checks of the documentation against the code (python3 >= 3.11: standard library only).
find_program(BT_DOCS_PYTHON3 NAMES python3)
if(BT_DOCS_PYTHON3)
  # Every link and path:function reference in README.md and docs/ resolves.
  add_test(NAME docs.links
           COMMAND ${BT_DOCS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/links_test.py ${PROJECT_SOURCE_DIR})
  # docs/scenario-reference.md against the keys and defaults the scenario reader resolves.
  add_test(NAME docs.scenario_reference
           COMMAND ${BT_DOCS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scenario_reference_test.py
                   $<TARGET_FILE:beamtire_cli> ${PROJECT_SOURCE_DIR})
endif()
