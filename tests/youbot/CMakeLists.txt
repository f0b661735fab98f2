if(NOT TARGET lida_youbot)
  return()
endif()

# The arm's model alone (no Bullet): the URDF reader and the body schema.
add_executable(lida_youbot_model_tests
  test_body_schema.cpp
  test_urdf.cpp)
target_link_libraries(lida_youbot_model_tests PRIVATE lida_youbot_model lida_catch_main)
target_compile_definitions(lida_youbot_model_tests PRIVATE
  LIDA_YOUBOT_URDF="${PROJECT_SOURCE_DIR}/worlds/youbot/urdf/youbot_arm.urdf")
lida_target_defaults(lida_youbot_model_tests)
catch_discover_tests(lida_youbot_model_tests TEST_PREFIX "youbot.")

add_executable(lida_youbot_tests
  test_config.cpp
  test_determinism.cpp
  test_faults.cpp
  test_grasp.cpp
  test_joint_friction.cpp
  test_kinematics.cpp
  test_limits.cpp
  test_sensors.cpp
  test_servo_response.cpp
  test_state.cpp)
target_link_libraries(lida_youbot_tests PRIVATE lida_youbot lida_catch_main)
target_compile_definitions(lida_youbot_tests PRIVATE
  LIDA_YOUBOT_URDF="${PROJECT_SOURCE_DIR}/worlds/youbot/urdf/youbot_arm.urdf")
lida_target_defaults(lida_youbot_tests)
catch_discover_tests(lida_youbot_tests TEST_PREFIX "youbot.")

# The world behind the framework interface, and `lida world probe` (needs the framework).
if(TARGET lida_mod_youbot_world AND TARGET lida)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(lida_youbot_world_tests
    test_world_adapter.cpp
    test_world_grasped_start.cpp
    test_world_probe_command.cpp
    test_world_inputs.cpp)
  target_link_libraries(lida_youbot_world_tests PRIVATE
    lida_builtins lida_mod_youbot_world nlohmann_json::nlohmann_json lida_catch_main)
  target_compile_definitions(lida_youbot_world_tests PRIVATE
    LIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LIDA_BINARY="$<TARGET_FILE:lida>")
  add_dependencies(lida_youbot_world_tests lida)
  lida_target_defaults(lida_youbot_world_tests)
  catch_discover_tests(lida_youbot_world_tests TEST_PREFIX "youbot.world.")
endif()
