# Build speed (docs/performance.md, "Build time"): ccache when it is installed, and the heavy
# third-party headers compiled once into precompiled headers that every target reuses.
#
# Where the time went before (a clean Release build on 2 cores): most translation units include
# lida/config.hpp, and with it yaml-cpp, nlohmann-json, spdlog and fmt, about 3 s of parsing
# each before a line of their own; 47 include Eigen (1.4-2 s), every test file Catch2's single
# header (1.2 s), and the command line's files CLI11 (6 s, header-only in Debian 12).

option(LIDA_CCACHE "Compile through ccache when it is installed" ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(lida_pch_default ON)
else()
  # clang refuses a precompiled header built with other -D definitions than the file's own,
  # and every target here has its own (lida_framework_EXPORTS, LIDA_SOURCE_DIR, ...).
  set(lida_pch_default OFF)
endif()
option(LIDA_PCH "Precompile the heavy third-party headers once for the targets that reuse them (GCC)" ${lida_pch_default})

if(LIDA_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(LIDA_CCACHE_PROGRAM ccache DOC "ccache, to reuse earlier compilations")
  if(LIDA_CCACHE_PROGRAM)
    # CCACHE_BASEDIR: paths inside the source tree are hashed relative to the compiler's
    # working folder, so two build folders of one tree (build/ and build-mpi/) and two clones
    # share their compilations. CCACHE_SLOPPINESS: what ccache needs to cache compilations
    # that use a precompiled header (its manual, "Precompiled headers").
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
        CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
        ${LIDA_CCACHE_PROGRAM})
    message(STATUS "ccache: ${LIDA_CCACHE_PROGRAM}")
  endif()
endif()

# GCC 12 loses the system-header mark of the lines it reads back from a precompiled header, and
# then reports libstdc++'s known false positives inside std::string's inlined code
# (char_traits.h: -Wstringop-overflow, -Warray-bounds, -Wstringop-overread; GCC bugs 105329,
# 105651), which a build without the header keeps quiet as the system header's. They are turned
# off where a precompiled header is used; the clang build (tests/fuzz, CI) and -DLIDA_PCH=OFF
# keep them.
set(lida_pch_options "")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set(lida_pch_options -Wno-stringop-overflow -Wno-array-bounds -Wno-stringop-overread)
endif()

# The headers every precompiled header holds: the standard library's most used ones and the
# libraries most files include through the kernel's headers.
set(lida_pch_headers
  <algorithm> <array> <atomic> <chrono> <cmath> <cstddef> <cstdint> <cstdio> <cstdlib> <cstring>
  <filesystem> <fstream> <functional> <iostream> <limits> <map> <memory> <mutex> <optional>
  <random> <set> <sstream> <stdexcept> <string> <string_view> <thread> <unordered_map> <utility>
  <variant> <vector>
  <yaml-cpp/yaml.h> <nlohmann/json.hpp> <fmt/format.h> <spdlog/spdlog.h>
  <Eigen/Dense> <Eigen/Geometry>)

# lida_setup_pch(): the carriers, one per kind of code GCC accepts a precompiled header for:
# position-independent code of a library (-fPIC), of an executable (-fPIE), and a test
# executable's, which also holds Catch2. Called before the project's folders are added.
function(lida_setup_pch)
  if(NOT LIDA_PCH OR NOT LIDA_BUILD_FRAMEWORK)
    return()
  endif()
  set(dir ${CMAKE_BINARY_DIR}/pch)
  file(WRITE ${dir}/carrier_lib.cpp.new "// The precompiled headers' carrier (cmake/LidaBuildSpeed.cmake).\n")
  file(WRITE ${dir}/carrier_exe.cpp.new "// The precompiled headers' carrier (cmake/LidaBuildSpeed.cmake).\nint main() { return 0; }\n")
  configure_file(${dir}/carrier_lib.cpp.new ${dir}/carrier_lib.cpp COPYONLY)
  configure_file(${dir}/carrier_exe.cpp.new ${dir}/carrier_exe.cpp COPYONLY)

  # The headers' include folders and definitions, gathered from their imported targets.
  add_library(lida_pch_deps INTERFACE)
  set(includes "")
  set(definitions "")
  foreach(dep yaml-cpp spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen)
    get_target_property(i ${dep} INTERFACE_INCLUDE_DIRECTORIES)
    get_target_property(d ${dep} INTERFACE_COMPILE_DEFINITIONS)
    if(i)
      list(APPEND includes ${i})
    endif()
    if(d)
      list(APPEND definitions ${d})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES includes)
  list(REMOVE_DUPLICATES definitions)
  set_target_properties(lida_pch_deps PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${includes}"
                        INTERFACE_COMPILE_DEFINITIONS "${definitions}")

  add_library(lida_pch_lib OBJECT EXCLUDE_FROM_ALL ${dir}/carrier_lib.cpp)
  add_executable(lida_pch_exe EXCLUDE_FROM_ALL ${dir}/carrier_exe.cpp)
  set(carriers lida_pch_lib lida_pch_exe)
  if(LIDA_BUILD_TESTS)
    add_executable(lida_pch_test EXCLUDE_FROM_ALL ${dir}/carrier_exe.cpp)
    target_link_libraries(lida_pch_test PRIVATE Catch2::Catch2)
    target_precompile_headers(lida_pch_test PRIVATE ${lida_pch_headers} <catch2/catch.hpp>)
    list(APPEND carriers lida_pch_test)
  endif()
  foreach(c ${carriers})
    target_link_libraries(${c} PRIVATE yaml-cpp spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen lida_warnings)
  endforeach()
  target_precompile_headers(lida_pch_lib PRIVATE ${lida_pch_headers})
  target_precompile_headers(lida_pch_exe PRIVATE ${lida_pch_headers})
endfunction()

# lida_apply_pch(<folder>): every target of the folder and its subfolders reuses a carrier's
# precompiled header, except
#   - a target that sets the property LIDA_NO_PCH or has precompiled headers of its own,
#   - a loadable module (the Python extension is compiled with other code-generation flags),
#   - Catch2's main (it defines CATCH_CONFIG_MAIN before it includes Catch2).
# A precompiled header the compiler cannot use for a file is reported (-Winvalid-pch) and the
# file is compiled from the headers' text, so the result is the same either way.
function(lida_apply_pch dir)
  if(NOT LIDA_PCH OR NOT TARGET lida_pch_lib)
    return()
  endif()
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(NOT type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$"
       OR t MATCHES "^lida_pch_(lib|exe|test)$" OR t STREQUAL "lida_catch_main")
      continue()
    endif()
    get_target_property(no_pch ${t} LIDA_NO_PCH)
    get_target_property(own ${t} PRECOMPILE_HEADERS)
    get_target_property(reused ${t} PRECOMPILE_HEADERS_REUSE_FROM)
    if(no_pch OR own OR reused)
      continue()
    endif()
    get_target_property(links ${t} LINK_LIBRARIES)
    if(type STREQUAL "EXECUTABLE" AND TARGET lida_pch_test
       AND ("lida_catch_main" IN_LIST links OR "Catch2::Catch2" IN_LIST links))
      set(carrier lida_pch_test)
    elseif(type STREQUAL "EXECUTABLE")
      set(carrier lida_pch_exe)
    else()
      set(carrier lida_pch_lib)
    endif()
    target_precompile_headers(${t} REUSE_FROM ${carrier})
    target_compile_options(${t} PRIVATE ${lida_pch_options})
    # The headers' include folders and definitions (not their libraries), for a file the
    # precompiled header is not valid for.
    target_include_directories(${t} SYSTEM PRIVATE $<TARGET_PROPERTY:lida_pch_deps,INTERFACE_INCLUDE_DIRECTORIES>)
    target_compile_definitions(${t} PRIVATE $<TARGET_PROPERTY:lida_pch_deps,INTERFACE_COMPILE_DEFINITIONS>)
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d IN LISTS subdirs)
    lida_apply_pch(${d})
  endforeach()
endfunction()
