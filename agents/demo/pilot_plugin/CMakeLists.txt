# The demo's plugin: a module loaded from a shared library at run time. It builds inside the
# lida tree and, unchanged, out of tree against an installed lida (see docs/writing_a_module.md):
#   cmake -S agents/demo/pilot_plugin -B build-plugin -Dlida_DIR=<prefix>/lib/cmake/lida
cmake_minimum_required(VERSION 3.20)
project(demo_pilot LANGUAGES CXX)
if(NOT TARGET lida::framework)
  find_package(lida REQUIRED)
endif()
lida_add_plugin(demo_pilot SOURCES pilot.cpp)
target_include_directories(demo_pilot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../include)
if(TARGET lida_framework)
  install(TARGETS demo_pilot LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/lida/plugins)
endif()
