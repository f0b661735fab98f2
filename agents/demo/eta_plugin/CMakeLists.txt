# An η policy from a plugin: the memory of errors over the last `window` errors only. It builds
# inside the lida tree and, unchanged, out of tree against an installed lida, which installs
# the η policy interface (lida::eta_policy) and the estimation library (lida::estimation)
# (see docs/writing_a_module.md, "An η policy of your own"):
#   cmake -S agents/demo/eta_plugin -B build-eta -Dlida_DIR=<prefix>/lib/cmake/lida
cmake_minimum_required(VERSION 3.20)
project(demo_eta LANGUAGES CXX)
if(NOT TARGET lida::framework)
  find_package(lida REQUIRED)
endif()
lida_add_plugin(demo_eta SOURCES recent_errors.cpp LIBS lida::eta_policy lida::estimation)
if(TARGET lida_framework)
  install(TARGETS demo_eta LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/lida/plugins)
endif()
