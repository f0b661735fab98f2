file(GLOB lida_world_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT lida_world_dirs)
foreach(dir ${lida_world_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST LIDA_EXCLUDE)
    add_subdirectory(${dir})
  endif()
endforeach()

# The headers of the bodies' models (worlds/*/model), installed because the installed headers
# of the standard modules include them (lift_sms.hpp the youBot's kinematics, the Kalman SMS's
# internal model the 1-D hand's dynamics).
file(GLOB lida_world_model_include_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*/model/include)
foreach(inc ${lida_world_model_include_dirs})
  install(DIRECTORY ${inc}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
