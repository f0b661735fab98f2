lida_add_module(demo
  SOURCES src/track_world.cpp src/senses_motor.cpp src/register.cpp
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include)
add_subdirectory(pilot_plugin)
add_subdirectory(eta_plugin)
