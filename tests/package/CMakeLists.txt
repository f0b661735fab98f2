# The Debian package and the installed tree (cmake/LidaPackage.cmake, docs/install.md):
# - package.deb_contents: cpack into a temporary folder makes lida_<version>_<arch>.deb with the
#   command, the Python package where Debian's python3 imports it, the configs, the URDF and
#   the CMake package, and a Depends line that dpkg-shlibdeps computed (skipped, exit 77,
#   only where dpkg-deb is missing);
# - package.installed_tree: `cmake --install` into a temporary prefix, run from another
#   folder, then moved: the shipped configs validate, the paper's agent, a demo plugin and the
#   Python package run, nothing is read from the source or build tree (strace, where it is
#   there), and a missing bundled URDF is a clear configuration error.
# tools/deb_check.sh goes further with apt (install, the paper, a plugin project, removal).
# Both take tens of seconds (cpack strips and installs everything): labelled `package`, so
# `ctest -LE package` leaves them out.
if(NOT TARGET lida)
  return()
endif()

add_test(NAME package.deb_contents
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_contents.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})
set_tests_properties(package.deb_contents PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS package)

set(lida_python_dir "")
if(TARGET lida_python)
  set(lida_python_dir ${LIDA_PYTHON_INSTALL_DIR})
endif()
add_test(NAME package.installed_tree
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/installed_tree.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} "${lida_python_dir}")
set_tests_properties(package.installed_tree PROPERTIES TIMEOUT 300 LABELS package)
