file(GLOB lida_module_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT lida_module_dirs)
foreach(dir ${lida_module_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST LIDA_EXCLUDE)
    add_subdirectory(${dir})
  endif()
endforeach()

# The public headers of the standard modules and of the estimation library, installed next to
# the framework's, so that a plugin can use or extend them (docs/writing_a_module.md).
file(GLOB lida_module_include_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/*/include ${CMAKE_CURRENT_SOURCE_DIR}/protocols/*/include)
foreach(inc ${lida_module_include_dirs})
  string(REGEX MATCH "^[^/]+" top ${inc})
  string(REGEX REPLACE "^protocols/([^/]+)/.*" "\\1" name ${inc})
  if(NOT top IN_LIST LIDA_EXCLUDE AND NOT name IN_LIST LIDA_EXCLUDE)
    install(DIRECTORY ${inc}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endforeach()
