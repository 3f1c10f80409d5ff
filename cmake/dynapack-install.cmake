# What `cmake --install` puts in place besides the targets' own rules: the
# CMake package (find_package(dynapack CONFIG), version file: same major)
# and a pkg-config file, both for dynapack::core.
include(CMakePackageConfigHelpers)
set(DYNAPACK_CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/dynapack")
install(EXPORT dynapackTargets NAMESPACE dynapack:: DESTINATION "${DYNAPACK_CMAKE_DESTINATION}")
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/dynapackConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/dynapackConfig.cmake" INSTALL_DESTINATION "${DYNAPACK_CMAKE_DESTINATION}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/dynapackConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/dynapackConfig.cmake" "${PROJECT_BINARY_DIR}/dynapackConfigVersion.cmake"
  DESTINATION "${DYNAPACK_CMAKE_DESTINATION}")
# Relative to the .pc file, so that `cmake --install --prefix` anywhere works.
file(RELATIVE_PATH DYNAPACK_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
configure_file("${PROJECT_SOURCE_DIR}/cmake/dynapack.pc.in" "${PROJECT_BINARY_DIR}/dynapack.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/dynapack.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
