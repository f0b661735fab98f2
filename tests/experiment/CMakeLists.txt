if(NOT TARGET lida_framework OR NOT TARGET lida_mod_wolpert1995 OR NOT TARGET lida_mod_hand1d_world)
  return()
endif()

# Test modules (a wrong-mass estimator, a long-term memory), as a plugin that agent files load.
lida_add_plugin(lida_experiment_fixture SOURCES fixtures/experiment_fixture.cpp LIBS lida_kalman_sms_model)
set_target_properties(lida_experiment_fixture PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fixtures)

add_executable(lida_experiment_tests
  support.cpp
  test_experiment_file.cpp
  test_output_dir.cpp
  test_runner.cpp
  test_hand1d_world.cpp
  test_wolpert1995.cpp
  test_dong2015.cpp
  test_cli.cpp
  test_sweep.cpp
  test_wolpert_agent.cpp
  test_paper_agent.cpp
  test_bench_paper.cpp
  test_override_errors.cpp)
target_link_libraries(lida_experiment_tests PRIVATE lida_builtins lida::experiment lida_hand1d lida_catch_main)
target_compile_definitions(lida_experiment_tests PRIVATE
  LIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LIDA_EXPERIMENT_CLI="$<TARGET_FILE:lida>"
  LIDA_EXPERIMENT_FIXTURE="$<TARGET_FILE:lida_experiment_fixture>")
add_dependencies(lida_experiment_tests lida lida_experiment_fixture)
lida_target_defaults(lida_experiment_tests)
catch_discover_tests(lida_experiment_tests TEST_PREFIX "experiment: ")
