# The files `lida new-plugin` writes: cli/plugin_template/*.in compiled in as raw strings, each
# with the path it gets in the project (@NAME@ the plugin's name). Rewritten only when changed.
set(lida_plugin_template_files "CMakeLists.txt.in=CMakeLists.txt" "plugin.cpp.in=@NAME@.cpp"
    "agent.yaml.in=@NAME@.yaml" "README.md.in=README.md")
set_property(GLOBAL PROPERTY LIDA_PLUGIN_TEMPLATE_FILES ${lida_plugin_template_files})
set(entries "")
foreach(entry ${lida_plugin_template_files})
  string(REPLACE "=" ";" parts "${entry}")
  list(GET parts 0 source)
  list(GET parts 1 path)
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/plugin_template/${source})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${source})
  file(READ ${source} text)
  string(APPEND entries "      {\"${path}\", R\"lida_template(${text})lida_template\"},\n")
endforeach()
set(template_src ${CMAKE_CURRENT_BINARY_DIR}/plugin_template.cpp)
file(WRITE ${template_src}.new "#include \"plugin_template.hpp\"\n\nnamespace lida::cli {\n\n"
  "const std::vector<TemplateFile>& plugin_template() {\n  static const std::vector<TemplateFile> files = {\n"
  "${entries}  };\n  return files;\n}\n\n}  // namespace lida::cli\n")
configure_file(${template_src}.new ${template_src} COPYONLY)

add_library(lida_cli_lib STATIC commands.cpp bench_tick.cpp bench_paper.cpp world_commands.cpp experiment_commands.cpp sweep_commands.cpp run_options.cpp
            option_checks.cpp plugin_path.cpp validate_commands.cpp new_plugin_command.cpp view_commands.cpp line_editor.cpp live_view.cpp
            ${template_src})
target_include_directories(lida_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lida_cli_lib PUBLIC lida_builtins lida::experiment lida::viewer lida::sdm CLI11::CLI11)
# The step prompt's line editing on a terminal (line_editor.cpp).
target_link_libraries(lida_cli_lib PRIVATE PkgConfig::LIBEDIT)
# The live view's HTTP server (live_view.cpp): cpp-httplib, Debian's build (a shared library
# with its header; its compile definitions come with the pkg-config target).
target_link_libraries(lida_cli_lib PRIVATE PkgConfig::HTTPLIB)
lida_target_defaults(lida_cli_lib)

add_executable(lida main.cpp)
target_link_libraries(lida PRIVATE lida_cli_lib)
lida_target_defaults(lida)
set_target_properties(lida PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS lida RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
