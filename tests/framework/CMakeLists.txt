if(NOT TARGET lida_framework)
  return()
endif()

# Plugins that fail in each way the loader must report.
lida_add_plugin(lida_fixture_duplicate SOURCES fixtures/duplicate_plugin.cpp)
lida_add_plugin(lida_fixture_bad_version SOURCES fixtures/bad_version_plugin.cpp)
lida_add_plugin(lida_fixture_throwing SOURCES fixtures/throwing_plugin.cpp)
add_library(lida_fixture_no_entry MODULE fixtures/no_entry.cpp)
foreach(t lida_fixture_duplicate lida_fixture_bad_version lida_fixture_no_entry lida_fixture_throwing)
  set_target_properties(${t} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fixtures PREFIX "lib")
endforeach()
# A world type with a `lida world` command, alone in its folder so that LIDA_PLUGIN_PATH can name it.
lida_add_plugin(lida_fixture_world_tool SOURCES fixtures/world_tool_plugin.cpp)
set_target_properties(lida_fixture_world_tool PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fixtures/world_tool)

# The project `lida new-plugin newplugin_sample` writes, configured here from the same templates
# (cli/plugin_template) and built as a plugin: test_new_plugin.cpp compares the written files
# with these and loads the library. CI builds a written project against the installed lida.
set(NAME newplugin_sample)
set(lida_new_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/new_plugin)
get_property(lida_plugin_template_files GLOBAL PROPERTY LIDA_PLUGIN_TEMPLATE_FILES)
foreach(entry ${lida_plugin_template_files})
  string(REPLACE "=" ";" parts "${entry}")
  list(GET parts 0 source)
  list(GET parts 1 path)
  string(CONFIGURE "${path}" path @ONLY)
  configure_file(${PROJECT_SOURCE_DIR}/cli/plugin_template/${source} ${lida_new_plugin_dir}/${path} @ONLY)
endforeach()
lida_add_plugin(newplugin_sample SOURCES ${lida_new_plugin_dir}/newplugin_sample.cpp)
set_target_properties(newplugin_sample PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${lida_new_plugin_dir}/build)

add_executable(lida_framework_tests
  test_scheduler.cpp
  test_activation.cpp
  test_learning.cpp
  test_config.cpp
  test_agent.cpp
  test_lifecycle.cpp
  test_plugins.cpp
  test_cli.cpp
  test_random.cpp
  test_world_signals.cpp
  test_fields.cpp
  test_extensions.cpp
  test_inputs.cpp
  test_validate.cpp
  test_new_plugin.cpp
  test_agent_inputs.cpp
  test_bundled_files.cpp
  support.cpp)
target_link_libraries(lida_framework_tests PRIVATE lida_cli_lib lida_catch_main)
target_compile_definitions(lida_framework_tests PRIVATE
  LIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LIDA_BINARY="$<TARGET_FILE:lida>"
  LIDA_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures"
  LIDA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  LIDA_PLUGIN_DIR="${LIDA_PLUGIN_OUTPUT_DIR}"
  LIDA_LIBRARY_DIR="$<TARGET_FILE_DIR:lida_framework>"
  LIDA_NEW_PLUGIN_DIR="${lida_new_plugin_dir}"
  LIDA_NEW_PLUGIN_LIB="$<TARGET_FILE:newplugin_sample>")
add_dependencies(lida_framework_tests lida demo_pilot lida_fixture_duplicate lida_fixture_bad_version lida_fixture_no_entry
  lida_fixture_throwing lida_fixture_world_tool newplugin_sample)
lida_target_defaults(lida_framework_tests)
catch_discover_tests(lida_framework_tests TEST_PREFIX "framework: ")
