# lida_builtins: register_builtins() (lida/registry.hpp), the registration of every built-in
# type. It calls the registration function of every library made with lida_add_module(), in the
# order they were added, so it is configured after modules/, worlds/ and agents/. The front ends
# link it: the command (cli/), the Python package (python/) and the tests.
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
