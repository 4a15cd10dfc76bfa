# `cmake --install` puts the library (one static archive per module and the umbrella target
# softdrone::softdrone), its headers under include/softdrone/, the CLI, the executables' opt-in
# runtime (softdrone::runtime) and a CMake package config in the prefix, so that another project
# does find_package(softdrone) and target_link_libraries(app PRIVATE softdrone::softdrone).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(SOFTDRONE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/softdrone)

get_property(softdrone_modules GLOBAL PROPERTY SOFTDRONE_MODULES)
install(TARGETS ${softdrone_modules} softdrone softdrone_runtime
        EXPORT softdroneTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        OBJECTS DESTINATION ${CMAKE_INSTALL_LIBDIR}/softdrone-runtime
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS softdrone_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/softdrone DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT softdroneTargets NAMESPACE softdrone:: DESTINATION ${SOFTDRONE_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/softdroneConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/softdroneConfig.cmake
                              INSTALL_DESTINATION ${SOFTDRONE_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/softdroneConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/softdroneConfig.cmake
              ${PROJECT_BINARY_DIR}/softdroneConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindNLopt.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindGnuplotIostream.cmake
        DESTINATION ${SOFTDRONE_CMAKE_DIR})
