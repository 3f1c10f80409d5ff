# ParaView plugin build (-DDYNAPACK_WITH_PARAVIEW=ON). The plugin lives in
# Dynapack/ because paraview_plugin_build adds the plugin's directory itself.
paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Dynapack/paraview.plugin"
  PROVIDES_PLUGINS dynapack_plugins
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON)

# ParaView loads plugins as shared libraries (a static build would make a
# static plugin, for static ParaView builds only); the modules follow.
set(BUILD_SHARED_LIBS ON)

# Installed in ParaView's plugin layout, <libdir>/paraview-5.11/plugins/
# Dynapack/Dynapack.so (Debian's own plugins' folder with --prefix /usr),
# with <libdir>/paraview-5.11/plugins/dynapack.plugins.xml marking it for
# auto-loading through PV_PLUGIN_CONFIG_FILE.
paraview_plugin_build(
  PLUGINS ${dynapack_plugins}
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
  PLUGINS_FILE_NAME "dynapack.plugins.xml"
  AUTOLOAD ${dynapack_plugins}
  ADD_INSTALL_RPATHS ON
  INSTALL_HEADERS OFF
  TARGET dynapack_paraview_plugins)

if(DYNAPACK_BUILD_TESTS)
  add_subdirectory("${PROJECT_SOURCE_DIR}/Testing/VTK" "${CMAKE_BINARY_DIR}/Testing/VTK")
  add_subdirectory("${PROJECT_SOURCE_DIR}/Testing/Python" "${CMAKE_BINARY_DIR}/Testing/Python")
endif()
