if(NOT TARGET lida_framework)
  return()
endif()

# The trace's events (docs/trace_format.md): the `trace` line, `truth`, `summaries`, the
# broadcast's coalitions, on the demo agent and, with the youBot world, the lifting agent.
add_executable(lida_trace_tests test_trace_events.cpp)
target_link_libraries(lida_trace_tests PRIVATE lida_builtins lida_catch_main)
target_compile_definitions(lida_trace_tests PRIVATE LIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET lida_mod_youbot_world AND TARGET lida_mod_lift_sms)
  target_compile_definitions(lida_trace_tests PRIVATE LIDA_TRACE_YOUBOT=1)
endif()
lida_target_defaults(lida_trace_tests)
catch_discover_tests(lida_trace_tests TEST_PREFIX "trace: ")
