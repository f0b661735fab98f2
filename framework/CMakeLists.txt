add_library(lida_framework SHARED
  src/activation.cpp
  src/agent.cpp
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
