if(NOT TARGET lida_framework)
  return()
endif()

# The trace's events (docs/trace_format.md): the `trace` line, `truth`, `summaries`, the
# broadcast's coalitions, on the demo agent and, with the youBot world, the lifting agent and
# the world's geometry and poses (--trace-world).
add_executable(lida_trace_tests test_trace_events.cpp)
target_link_libraries(lida_trace_tests PRIVATE lida_builtins lida_catch_main)
target_compile_definitions(lida_trace_tests PRIVATE LIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(lida_trace_tests PRIVATE LIDA_BINARY="$<TARGET_FILE:lida>")
add_dependencies(lida_trace_tests lida)
if(TARGET lida_mod_youbot_world AND TARGET lida_mod_lift_sms)
  target_link_libraries(lida_trace_tests PRIVATE lida_mod_youbot_world)
  target_compile_definitions(lida_trace_tests PRIVATE LIDA_TRACE_YOUBOT=1
                             LIDA_YOUBOT_URDF="${PROJECT_SOURCE_DIR}/worlds/youbot/urdf/youbot_arm.urdf")
endif()
lida_target_defaults(lida_trace_tests)
catch_discover_tests(lida_trace_tests TEST_PREFIX "trace: ")
