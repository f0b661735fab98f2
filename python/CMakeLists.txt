# The `lida` Python package (docs/python.md): the extension `lida._lida` (pybind11) over the
# kernel, the experiment library and the built-in types, and the pure-Python layer
# (python/lida/__init__.py) that turns result files into pandas DataFrames. Built into
# <build>/python/lida, so `PYTHONPATH=<build>/python` imports it from the build tree.
#
# The interpreter is Debian's /usr/bin/python3 by default (the one with numpy, pandas, scipy and
# matplotlib); -DPython_EXECUTABLE=/path/to/python3 picks another.
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the lida package is built for")
endif()
find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()

set(lida_python_found OFF)
if(Python_FOUND AND pybind11_FOUND)
  set(lida_python_found ON)
endif()
# Not by default in a sanitizer build: an instrumented extension loads into an interpreter only
# with the sanitizer runtimes preloaded (LD_PRELOAD), which its tests do not do.
set(lida_python_default ${lida_python_found})
if(LIDA_SANITIZE OR LIDA_FUZZ)
  set(lida_python_default OFF)
endif()
option(LIDA_PYTHON "Build the lida Python package (pybind11; docs/python.md)" ${lida_python_default})
if(NOT LIDA_PYTHON)
  if(NOT lida_python_found)
    message(STATUS "lida Python package: off (needs pybind11-dev and python3-dev)")
  elseif(LIDA_SANITIZE OR LIDA_FUZZ)
    message(STATUS "lida Python package: off in a sanitizer build (-DLIDA_PYTHON=ON builds it)")
  endif()
  return()
endif()
if(NOT lida_python_found)
  message(FATAL_ERROR "LIDA_PYTHON=ON needs pybind11 (pybind11-dev) and the Python 3 development files (python3-dev)")
endif()
message(STATUS "lida Python package: on, for ${Python_EXECUTABLE} (Python ${Python_VERSION}, pybind11 ${pybind11_VERSION})")

set(lida_python_dir ${CMAKE_BINARY_DIR}/python/lida)
# NO_EXTRAS: no link-time optimisation (its serial-compilation note would break the warning-free build).
pybind11_add_module(lida_python MODULE NO_EXTRAS src/module.cpp src/agent.cpp src/runs.cpp src/convert.cpp)
target_link_libraries(lida_python PRIVATE lida_builtins lida::experiment)
lida_target_defaults(lida_python)
set_target_properties(lida_python PROPERTIES OUTPUT_NAME _lida LIBRARY_OUTPUT_DIRECTORY ${lida_python_dir})

# The pure-Python files, copied next to the extension (again whenever one changes).
set(lida_python_files __init__.py __init__.pyi _errors.py py.typed)
foreach(f ${lida_python_files})
  configure_file(lida/${f} ${lida_python_dir}/${f} COPYONLY)
endforeach()

# Installed into the interpreter's package directory under the prefix: Debian's
# lib/python3/dist-packages for the prefix /usr, lib/python3.X/dist-packages (Debian) or
# lib/python3.X/site-packages (elsewhere) for any other prefix.
if(NOT DEFINED LIDA_PYTHON_INSTALL_DIR)
  if(Python_SITEARCH MATCHES "dist-packages")
    if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
      set(dir lib/python3/dist-packages)
    else()
      set(dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
    endif()
  else()
    set(dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
  endif()
  set(LIDA_PYTHON_INSTALL_DIR ${dir} CACHE STRING "Where cmake --install puts the lida package, relative to the prefix")
endif()
file(RELATIVE_PATH lida_python_rpath ${CMAKE_INSTALL_PREFIX}/${LIDA_PYTHON_INSTALL_DIR}/lida
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(lida_python PROPERTIES INSTALL_RPATH "$ORIGIN/${lida_python_rpath}")
install(TARGETS lida_python LIBRARY DESTINATION ${LIDA_PYTHON_INSTALL_DIR}/lida)
foreach(f ${lida_python_files})
  install(FILES lida/${f} DESTINATION ${LIDA_PYTHON_INSTALL_DIR}/lida)
endforeach()

if(LIDA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
