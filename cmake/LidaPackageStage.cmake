# Run by cpack (CPACK_PRE_BUILD_SCRIPTS, cmake/LidaPackage.cmake) once the files to package are
# staged and before the package is made: moves the Python package from the build's
# LIDA_PYTHON_INSTALL_DIR to Debian's lib/python3/dist-packages, where /usr/bin/python3 imports
# it. Both are three folders below the prefix, so the extension's RPATH ($ORIGIN/../../..,
# the prefix's lib) still holds.

if(NOT CPACK_LIDA_PYTHON_INSTALL_DIR OR CPACK_LIDA_PYTHON_INSTALL_DIR STREQUAL CPACK_LIDA_PYTHON_PACKAGE_DIR)
  return()
endif()

# The staged tree: CPACK_TEMPORARY_INSTALL_DIRECTORY holds <prefix>/... (the monolithic package).
set(stage ${CPACK_TEMPORARY_INSTALL_DIRECTORY}${CPACK_PACKAGING_INSTALL_PREFIX})
set(from ${stage}/${CPACK_LIDA_PYTHON_INSTALL_DIR}/lida)
set(to ${stage}/${CPACK_LIDA_PYTHON_PACKAGE_DIR}/lida)
if(NOT IS_DIRECTORY ${from})
  message(FATAL_ERROR "lida package: the Python package is not where the build installs it: ${from} is missing")
endif()

string(REGEX MATCHALL "[^/]+" from_parts ${CPACK_LIDA_PYTHON_INSTALL_DIR})
string(REGEX MATCHALL "[^/]+" to_parts ${CPACK_LIDA_PYTHON_PACKAGE_DIR})
list(LENGTH from_parts from_depth)
list(LENGTH to_parts to_depth)
if(NOT from_depth EQUAL to_depth)
  message(FATAL_ERROR "lida package: ${CPACK_LIDA_PYTHON_INSTALL_DIR} and ${CPACK_LIDA_PYTHON_PACKAGE_DIR} lie at "
                      "different depths below the prefix, so the extension's RPATH would not find lib/: configure "
                      "with -DLIDA_PYTHON_INSTALL_DIR=${CPACK_LIDA_PYTHON_PACKAGE_DIR}")
endif()

if(EXISTS ${to})
  message(FATAL_ERROR "lida package: ${to} is staged already")
endif()
get_filename_component(to_parent ${to} DIRECTORY)
file(MAKE_DIRECTORY ${to_parent})
file(RENAME ${from} ${to})

# Remove the folders the move emptied (lib/python3.X/dist-packages, lib/python3.X).
get_filename_component(dir ${from} DIRECTORY)
while(NOT dir STREQUAL stage AND IS_DIRECTORY ${dir})
  file(GLOB left ${dir}/*)
  if(left)
    break()
  endif()
  file(REMOVE_RECURSE ${dir})
  get_filename_component(dir ${dir} DIRECTORY)
endwhile()
message(STATUS "lida package: the Python package goes to ${CPACK_PACKAGING_INSTALL_PREFIX}/${CPACK_LIDA_PYTHON_PACKAGE_DIR}/lida")
