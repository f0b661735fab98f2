add_library(lida_framework SHARED
  src/activation.cpp
  src/agent.cpp
  src/bundled_files.cpp
  src/config.cpp
  src/error.cpp
  src/events.cpp
  src/fields.cpp
  src/learning.cpp
  src/files.cpp
  src/format.cpp
  src/logging.cpp
  src/messages.cpp
  src/module.cpp
  src/node_structure.cpp
  src/params.cpp
  src/plugin.cpp
  src/random.cpp
  src/registry.cpp
  src/stepper.cpp
  src/task.cpp
  src/task_manager.cpp
  src/world.cpp
  src/yaml_checks.cpp
  src/yaml_source.cpp
)
add_library(lida::framework ALIAS lida_framework)
set_target_properties(lida_framework PROPERTIES OUTPUT_NAME lida EXPORT_NAME framework)
target_include_directories(lida_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(lida_framework PUBLIC cxx_std_20)
target_link_libraries(lida_framework PUBLIC yaml-cpp spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE ${CMAKE_DL_LIBS})
lida_target_defaults(lida_framework)
# Where bundled_files.cpp finds the shipped files: the build tree's sources when the library is
# the build tree's own, else the data directory relative to the installed library directory.
# The build tree's library directory is compared as a string (an installed lida does not even
# look at it), so it is spelled with its symbolic links resolved, as the library finds itself.
file(RELATIVE_PATH lida_data_dir_from_libdir ${CMAKE_INSTALL_FULL_LIBDIR} ${CMAKE_INSTALL_FULL_DATADIR}/lida)
file(MAKE_DIRECTORY ${CMAKE_LIBRARY_OUTPUT_DIRECTORY})
file(REAL_PATH ${CMAKE_LIBRARY_OUTPUT_DIRECTORY} lida_build_library_dir)
set_source_files_properties(src/bundled_files.cpp PROPERTIES COMPILE_DEFINITIONS
  "LIDA_BUILD_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";LIDA_BUILD_LIBRARY_DIR=\"${lida_build_library_dir}\";LIDA_DATA_DIR_FROM_LIBDIR=\"${lida_data_dir_from_libdir}\"")
# Installation: headers, the library and a CMake package, so that a plugin builds out of
# tree with find_package(lida) and lida_add_plugin().
include(CMakePackageConfigHelpers)
install(TARGETS lida_framework EXPORT lidaTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/lida DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT lidaTargets NAMESPACE lida:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lida)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/lidaConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lidaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lida)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lidaConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lidaConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/lidaConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/LidaPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lida)
