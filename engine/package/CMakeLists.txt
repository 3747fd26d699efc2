# `cmake --install build --prefix P`: the libraries, the public headers, the program, the
# Python module and beamtireConfig.cmake, so that another project can do
#   find_package(beamtire REQUIRED)
#   target_link_libraries(app PRIVATE beamtire::engine)
# (examples/consumer/). Headers keep their folder: #include "engine/simulation.h".
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(BT_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/beamtire)

# Exported names: beamtire::engine, beamtire::magicformula, ...
set(BT_EXPORTED bt_options bt_integrators bt_terrain bt_contact bt_beamtire bt_magicformula
                bt_mf_fit bt_engine)
foreach(t ${BT_EXPORTED})
  string(REGEX REPLACE "^bt_" "" name ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${name})
endforeach()
install(TARGETS ${BT_EXPORTED} EXPORT beamtireTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS beamtire_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

foreach(dir integrators terrain contact beamtire magicformula engine)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir}
          FILES_MATCHING PATTERN "*.h"
          PATTERN "python" EXCLUDE PATTERN "package" EXCLUDE)
endforeach()

install(EXPORT beamtireTargets NAMESPACE beamtire:: DESTINATION ${BT_CMAKE_INSTALL_DIR})
configure_package_config_file(beamtireConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/beamtireConfig.cmake
                              INSTALL_DESTINATION ${BT_CMAKE_INSTALL_DIR}
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/beamtireConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/beamtireConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/beamtireConfigVersion.cmake
        DESTINATION ${BT_CMAKE_INSTALL_DIR})
