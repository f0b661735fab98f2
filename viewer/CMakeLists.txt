# The viewer page (docs/viewer.md) and the reading of trace files for it: a library beside the
# experiment machinery that uses the kernel only (for its errors), linked by the command line.
#
# The page's scripts come from npm (package.json, pinned by package-lock.json: three.js for the
# 3-D replay, uPlot for the plot, esbuild to bundle them); tools/setup.sh installs them with
# `npm ci`. At build time build.mjs bundles web/ into one script, inlines it and the styles
# into the page, and writes the page as a C++ source: lida needs nothing of it at run time.
find_program(LIDA_NODE NAMES node nodejs DOC "Node.js, to bundle the viewer page")
set(lida_viewer_missing "")
if(NOT LIDA_NODE)
  set(lida_viewer_missing "node is not installed")
else()
  foreach(package esbuild three uplot)
    if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/${package}/package.json)
      set(lida_viewer_missing "viewer/node_modules/${package} is missing")
      break()
    endif()
  endforeach()
endif()
# AUTO (the default) builds the page when Node.js and the viewer's libraries are there, and else
# a lida whose `lida view` and `lida run --view` say the page was left out: the main job
# (tools/run.sh) needs neither, and tools/setup.sh without --main installs both.
set(LIDA_VIEWER_PAGE AUTO CACHE STRING "Bundle the viewer page into lida: ON, OFF or AUTO (when Node.js and viewer/node_modules are there)")
set_property(CACHE LIDA_VIEWER_PAGE PROPERTY STRINGS AUTO ON OFF)
if(LIDA_VIEWER_PAGE STREQUAL "AUTO")
  if(lida_viewer_missing STREQUAL "")
    set(lida_viewer_page ON)
  else()
    set(lida_viewer_page OFF)
    message(STATUS "viewer page: off (${lida_viewer_missing}: tools/setup.sh installs Node.js and runs `npm ci` in viewer/)")
  endif()
elseif(LIDA_VIEWER_PAGE)
  if(NOT lida_viewer_missing STREQUAL "")
    message(FATAL_ERROR "LIDA_VIEWER_PAGE=ON: the viewer page is bundled with Node.js, and ${lida_viewer_missing}: "
                        "run tools/setup.sh (it installs Node.js and the viewer's JavaScript libraries with `npm ci` in viewer/)")
  endif()
  set(lida_viewer_page ON)
else()
  set(lida_viewer_page OFF)
endif()

if(NOT lida_viewer_page AND LIDA_BUILD_TESTS)
  if(lida_viewer_missing STREQUAL "" OR NOT LIDA_VIEWER_PAGE STREQUAL "AUTO")
    set(lida_viewer_missing "LIDA_VIEWER_PAGE is ${LIDA_VIEWER_PAGE}")
  endif()
  message(FATAL_ERROR "The tests need the viewer page, and ${lida_viewer_missing}: run tools/setup.sh (it installs "
                      "Node.js and the viewer's JavaScript libraries), or configure with -DLIDA_BUILD_TESTS=OFF")
endif()
if(lida_viewer_page)
  file(GLOB lida_viewer_web CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
  set(lida_viewer_page_src ${CMAKE_CURRENT_BINARY_DIR}/page_template.cpp)
  add_custom_command(OUTPUT ${lida_viewer_page_src}
    COMMAND ${LIDA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${lida_viewer_page_src}
    DEPENDS ${lida_viewer_web} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    COMMENT "Bundling the viewer page (viewer/web with three.js and uPlot)"
    VERBATIM)
else()
  # No page: viewer_page_available() is false, and viewer_page() says why.
  set(lida_viewer_page_src ${CMAKE_CURRENT_BINARY_DIR}/page_left_out.cpp)
  file(CONFIGURE OUTPUT ${lida_viewer_page_src} CONTENT [=[
// The viewer page was left out of this build (viewer/CMakeLists.txt, LIDA_VIEWER_PAGE).
#include <cstddef>
#include <string_view>

namespace lida::viewer::detail {

extern const std::string_view kPageTemplate[];
extern const std::size_t kPageTemplateParts;

const std::string_view kPageTemplate[] = {std::string_view()};
const std::size_t kPageTemplateParts = 0;

}  // namespace lida::viewer::detail
]=])
endif()

add_library(lida_viewer STATIC src/page.cpp src/trace_file.cpp ${lida_viewer_page_src})
add_library(lida::viewer ALIAS lida_viewer)
target_include_directories(lida_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lida_viewer PUBLIC lida::framework)
lida_target_defaults(lida_viewer)
