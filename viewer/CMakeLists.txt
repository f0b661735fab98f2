# The viewer page (docs/viewer.md) and the reading of trace files for it: a library beside the
# experiment machinery that uses the kernel only (for its errors), linked by the command line.
#
# The page's scripts come from npm (package.json, pinned by package-lock.json: three.js for the
# 3-D replay, uPlot for the plot, esbuild to bundle them); tools/setup.sh installs them with
# `npm ci`. At build time build.mjs bundles web/ into one script, inlines it and the styles
# into the page, and writes the page as a C++ source: lida needs nothing of it at run time.
find_program(LIDA_NODE NAMES node nodejs DOC "Node.js, to bundle the viewer page")
if(NOT LIDA_NODE)
  message(FATAL_ERROR "The viewer page is bundled with Node.js, and node is not installed: run tools/setup.sh")
endif()
foreach(package esbuild three uplot)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/${package}/package.json)
    message(FATAL_ERROR "viewer/node_modules/${package} is missing: run tools/setup.sh "
                        "(it installs the viewer's JavaScript libraries with `npm ci` in viewer/)")
  endif()
endforeach()

file(GLOB lida_viewer_web CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
set(lida_viewer_page_src ${CMAKE_CURRENT_BINARY_DIR}/page_template.cpp)
add_custom_command(OUTPUT ${lida_viewer_page_src}
  COMMAND ${LIDA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${lida_viewer_page_src}
  DEPENDS ${lida_viewer_web} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "Bundling the viewer page (viewer/web with three.js and uPlot)"
  VERBATIM)

add_library(lida_viewer STATIC src/page.cpp src/trace_file.cpp ${lida_viewer_page_src})
add_library(lida::viewer ALIAS lida_viewer)
target_include_directories(lida_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lida_viewer PUBLIC lida::framework)
lida_target_defaults(lida_viewer)
