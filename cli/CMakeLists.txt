# register_builtins(): calls the registration function of every library made with
# lida_add_module(), in the order they were added.
get_property(lida_builtins GLOBAL PROPERTY LIDA_BUILTINS)
set(decls "")
set(calls "")
set(libs "")
foreach(b ${lida_builtins})
  string(APPEND decls "extern \"C\" void lida_register_${b}(lida::Registry&);\n")
  string(APPEND calls "  lida_register_${b}(registry);\n")
  list(APPEND libs lida_mod_${b})
endforeach()
set(builtins_src ${CMAKE_CURRENT_BINARY_DIR}/builtins.cpp)
file(CONFIGURE OUTPUT ${builtins_src} CONTENT
"#include <lida/registry.hpp>\n\n@decls@\nnamespace lida {\nvoid register_builtins(Registry& registry) {\n@calls@}\n}  // namespace lida\n" @ONLY)
add_library(lida_builtins STATIC ${builtins_src})
target_link_libraries(lida_builtins PUBLIC lida::framework ${libs})

add_library(lida_cli_lib STATIC commands.cpp bench_tick.cpp bench_paper.cpp world_commands.cpp experiment_commands.cpp sweep_commands.cpp run_options.cpp
            option_checks.cpp plugin_path.cpp)
target_include_directories(lida_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lida_cli_lib PUBLIC lida_builtins lida::experiment CLI11::CLI11)
lida_target_defaults(lida_cli_lib)

add_executable(lida main.cpp)
target_link_libraries(lida PRIVATE lida_cli_lib)
lida_target_defaults(lida)
set_target_properties(lida PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS lida RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
