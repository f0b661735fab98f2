# The Debian package of lida (docs/install.md): in the build folder
#   cpack -G DEB          (or: cmake --build . --target package)
# writes lida_<version>_<arch>.deb, which installs under /usr: the `lida` command, the shared
# libraries, the demo plugins, the headers and the CMake package (find_package(lida)), the
# Python package (/usr/lib/python3/dist-packages/lida), and under /usr/share/lida the shipped
# configuration files, the youBot's URDF, the plot scripts and the Python examples.
#
# cpack installs the build into a staging folder of its own under the prefix
# CPACK_PACKAGING_INSTALL_PREFIX (/usr), so the build's CMAKE_INSTALL_PREFIX (/usr/local by
# default, for `cmake --install`) need not change. Everything lida reads at run time is found
# from where its library lies (lida::bundled_path), so the package's files are found under
# /usr whatever prefix the build was configured for.

if(NOT TARGET lida)
  message(STATUS "lida Debian package: off (the framework and the command line are not built)")
  return()
endif()

# What an installed lida ships besides the targets' own install rules (those are in each
# component's CMakeLists.txt): the configuration files the paper, the demos, the sweeps and the
# world tools read, the Python examples (they find ../../config beside them), and the licence.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lida/config
        FILES_MATCHING PATTERN "*.yaml")
install(PROGRAMS ${PROJECT_SOURCE_DIR}/examples/python/fit_peak.py ${PROJECT_SOURCE_DIR}/examples/python/step_lifting.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/lida/examples/python)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/lida RENAME copyright)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME lida)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "The lida-cpp authors")
set(CPACK_PACKAGE_CONTACT "The lida-cpp authors")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "LIDA-style cognitive agent framework with the Dong, Franklin & Agrawal (2015) lifting agent")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR})

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # lida_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
  "A LIDA-style cognitive agent framework in C++: discrete ticks, tasks and codelets, modules
wired by configuration, plugins as shared libraries, cognitive cycles to step through, a Bullet
youBot arm world, the experiment runner and the paper's lifting agent with both of its
experiments (/usr/share/lida/config/experiments/paper.yaml). Also the headers and the CMake
package for plugins (find_package(lida)) and the Python package `lida`.")

# The run-time libraries come from dpkg-shlibdeps, which reads what the binaries link.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# What dpkg-shlibdeps cannot see:
# - the interpreter of the Python package (its extension is built for one Python version) and
#   of the plot scripts, matplotlib for the figures, numpy for the Python examples. The paper's
#   figures are part of what lida is for, so these are Depends.
set(lida_deb_depends "python3, python3-numpy, python3-matplotlib")
if(TARGET lida_python AND Python_EXECUTABLE)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import sys; print('%d.%d' % sys.version_info[:2])"
                  OUTPUT_VARIABLE lida_python_version OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE result)
  if(result EQUAL 0 AND lida_python_version MATCHES "^3\\.([0-9]+)$")
    math(EXPR lida_python_next "${CMAKE_MATCH_1} + 1")
    set(lida_deb_depends "python3 (>= ${lida_python_version}~), python3 (<< 3.${lida_python_next}), python3-numpy, python3-matplotlib")
  endif()
endif()
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${lida_deb_depends}")
# - what a plugin's build needs for find_package(lida) (cmake/lidaConfig.cmake.in's
#   find_dependency calls: yaml-cpp, spdlog, fmt, nlohmann_json, Eigen3; the installed headers
#   include theirs), CMake and a C++20 compiler. Recommends, not Depends: running agents,
#   experiments, sweeps and the Python package needs none of them, and apt installs
#   Recommends by default, so `apt install ./lida_*.deb` can build a plugin while
#   `--no-install-recommends` gives a run-time-only installation. pandas turns results into
#   DataFrames in the Python package (imported when asked for).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
  "cmake (>= 3.20), g++ (>= 4:12), libyaml-cpp-dev, libspdlog-dev, libfmt-dev, nlohmann-json3-dev, libeigen3-dev, python3-pandas")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-scipy")  # examples/python/fit_peak.py

# Python writes bytecode beside the package's modules when root imports them; it is no file of
# the package, so prerm removes it and removing the package leaves nothing behind.
set(lida_deb_prerm ${CMAKE_BINARY_DIR}/debian/prerm)
file(WRITE ${lida_deb_prerm} "#!/bin/sh\nset -e\nrm -rf /usr/lib/python3/dist-packages/lida/__pycache__\n")
file(CHMOD ${lida_deb_prerm} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
     WORLD_READ WORLD_EXECUTE)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${lida_deb_prerm})
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

# Debian's python3 imports packages from /usr/lib/python3/dist-packages. The build installs the
# Python package into LIDA_PYTHON_INSTALL_DIR, chosen for its configured prefix
# (python/CMakeLists.txt: lib/python3.X/dist-packages for /usr/local); the staged copy is moved
# there before the package is made (cmake/LidaPackageStage.cmake).
if(TARGET lida_python)
  set(CPACK_LIDA_PYTHON_INSTALL_DIR ${LIDA_PYTHON_INSTALL_DIR})
  set(CPACK_LIDA_PYTHON_PACKAGE_DIR lib/python3/dist-packages)
  set(CPACK_PRE_BUILD_SCRIPTS ${CMAKE_CURRENT_LIST_DIR}/LidaPackageStage.cmake)
endif()

# `make package_source`: the sources without build folders and the viewer's copied node_modules.
set(CPACK_SOURCE_GENERATOR TGZ)
set(CPACK_SOURCE_IGNORE_FILES "/\\\\.git/" "/build[^/]*/" "/viewer/node_modules/" "/results[^/]*/" "/out[^/]*/"
    "/ci-logs/" "__pycache__")

include(CPack)
