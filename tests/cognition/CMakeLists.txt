if(NOT TARGET lida_framework)
  return()
endif()
add_executable(lida_cognition_tests test_modules.cpp test_pam.cpp)
target_link_libraries(lida_cognition_tests PRIVATE lida_builtins lida_catch_main)
lida_target_defaults(lida_cognition_tests)
catch_discover_tests(lida_cognition_tests TEST_PREFIX "cognition: ")

# The paper's lifting agent (config/agents/lifting.yaml) through its cognitive cycle on the
# youBot world.
if(TARGET lida_mod_youbot_world AND TARGET lida_mod_lift_sms)
  add_executable(lida_lifting_cycle_tests test_lifting_cycle.cpp)
  target_link_libraries(lida_lifting_cycle_tests PRIVATE lida_builtins lida_catch_main)
  target_compile_definitions(lida_lifting_cycle_tests PRIVATE LIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  lida_target_defaults(lida_lifting_cycle_tests)
  catch_discover_tests(lida_lifting_cycle_tests TEST_PREFIX "cognition: ")
endif()

# The optional parts of attention, procedural memory and action selection: stochastic
# selection, neighbourhood and default codelets, base-level learning of codelets and schemes.
add_executable(lida_selection_tests test_selection.cpp)
target_link_libraries(lida_selection_tests PRIVATE lida_builtins lida_catch_main)
lida_target_defaults(lida_selection_tests)
catch_discover_tests(lida_selection_tests TEST_PREFIX "cognition: ")
