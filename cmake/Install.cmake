# `cmake --install`: the clamber CLI, the three static libraries, their headers under
# include/clamber (included as "geometry/Mesh.h", "src/planner/Planner.h", ...) and a CMake
# package: find_package(clamber) gives clamber::geometry, clamber::fields, clamber::core.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CLAMBER_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/clamber)
set(CLAMBER_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/clamber)

foreach(component geometry fields core)
  set_target_properties(clamber_${component} PROPERTIES EXPORT_NAME ${component})
  add_library(clamber::${component} ALIAS clamber_${component})
endforeach()

install(TARGETS clamber_geometry clamber_fields clamber_core EXPORT clamberTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CLAMBER_INSTALL_INCLUDEDIR})
install(TARGETS clamber RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(folder geometry fields src)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${CLAMBER_INSTALL_INCLUDEDIR}/${folder}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT clamberTargets NAMESPACE clamber:: DESTINATION ${CLAMBER_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/clamberConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/clamberConfig.cmake INSTALL_DESTINATION ${CLAMBER_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/clamberConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/clamberConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/clamberConfigVersion.cmake
        DESTINATION ${CLAMBER_INSTALL_CMAKEDIR})
