# The installed C++ package: find_package(mixme) then target_link_libraries(app mixme::mixme).
# Installs every component library (static), the public headers (include/mixme/<component>/),
# the exported targets and mixmeConfig.cmake, which finds the dependencies the static
# libraries need (cmake/mixmeConfig.cmake.in).
include(CMakePackageConfigHelpers)

get_property(_mixme_components GLOBAL PROPERTY MIXME_COMPONENTS)
install(TARGETS mixme ${_mixme_components} EXPORT mixmeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(_component ${_mixme_components})
  string(REGEX REPLACE "^mixme_" "" _folder ${_component})
  install(DIRECTORY src/mixme/${_folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mixme/${_folder}
          FILES_MATCHING PATTERN "*.h")
endforeach()

set(MIXME_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mixme)
install(EXPORT mixmeTargets NAMESPACE mixme:: DESTINATION ${MIXME_CMAKE_INSTALL_DIR})
configure_package_config_file(cmake/mixmeConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/package/mixmeConfig.cmake
                              INSTALL_DESTINATION ${MIXME_CMAKE_INSTALL_DIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/mixmeConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/mixmeConfig.cmake
              ${PROJECT_BINARY_DIR}/package/mixmeConfigVersion.cmake
        DESTINATION ${MIXME_CMAKE_INSTALL_DIR})
