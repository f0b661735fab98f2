# Bullet youBot arm world: a standalone physics library (no framework dependency), on top of
# the arm's model (model/: URDF, kinematics, parameters; no Bullet).
find_package(nlohmann_json 3 REQUIRED)

set(LIDA_YOUBOT_URDF ${CMAKE_CURRENT_SOURCE_DIR}/urdf/youbot_arm.urdf)
add_subdirectory(model)

add_library(lida_youbot
  src/bullet_scene.cpp
  src/probe.cpp
  src/youbot_world.cpp)
target_include_directories(lida_youbot PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lida_youbot
  PUBLIC lida_youbot_model Eigen3::Eigen
  PRIVATE PkgConfig::BULLET nlohmann_json::nlohmann_json)
lida_target_defaults(lida_youbot)

# Scripted reach-grasp-lift of 0.1/0.2/0.3 kg; prints the table, writes probe.json.
add_executable(youbot_probe apps/youbot_probe.cpp)
target_link_libraries(youbot_probe PRIVATE lida_youbot)
lida_target_defaults(youbot_probe)

# Physics steps per second: bare Bullet loop against YoubotWorld::advance().
add_executable(youbot_bench apps/youbot_bench.cpp)
target_include_directories(youbot_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(youbot_bench PRIVATE lida_youbot PkgConfig::BULLET)
lida_target_defaults(youbot_bench)

# The bundled robot and plot script, for an installed lida.
install(FILES urdf/youbot_arm.urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/lida/youbot)
install(PROGRAMS scripts/plot_pose.py scripts/plot_lift_response.py DESTINATION ${CMAKE_INSTALL_DATADIR}/lida/youbot)

# The world behind the framework's World interface (type `youbot`), built into lida like
# every module. Only with the framework (LIDA_BUILD_FRAMEWORK=ON).
if(TARGET lida_framework)
  lida_add_module(youbot_world
    SOURCES adapter/src/world_adapter.cpp adapter/src/world_config_reader.cpp adapter/src/probe_tool.cpp
    LIBS lida_youbot
    INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/adapter/include)

  # Physics steps per second through the adapter against YoubotWorld::advance().
  add_executable(youbot_world_bench apps/youbot_world_bench.cpp)
  target_link_libraries(youbot_world_bench PRIVATE lida_mod_youbot_world)
  lida_target_defaults(youbot_world_bench)
endif()
