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
  test_output_guard.cpp
  test_runner.cpp
  test_hand1d_world.cpp
  test_wolpert1995.cpp
  test_dong2015.cpp
  test_cli.cpp
  test_sweep.cpp
  test_unit_store.cpp
  test_wolpert_agent.cpp
  test_paper_agent.cpp
  test_bench_paper.cpp
  test_log_options.cpp
  test_override_errors.cpp)
target_link_libraries(lida_experiment_tests PRIVATE lida_builtins lida::experiment lida_hand1d lida_catch_main)
target_compile_definitions(lida_experiment_tests PRIVATE
  LIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LIDA_EXPERIMENT_CLI="$<TARGET_FILE:lida>"
  LIDA_EXPERIMENT_FIXTURE="$<TARGET_FILE:lida_experiment_fixture>")
add_dependencies(lida_experiment_tests lida lida_experiment_fixture)
lida_target_defaults(lida_experiment_tests)
catch_discover_tests(lida_experiment_tests TEST_PREFIX "experiment: ")

# --resume: runs interrupted with SIGINT and resumed, compared byte for byte with uninterrupted
# ones (a shell script drives the processes; .ci/run resumes an MPI run).
set(lida_resume_tests
  "resume: an experiment interrupted after some units and resumed writes the files of an uninterrupted run|experiment"
  "resume: refused with the first differing line of effective_config.yaml, or with nothing to resume|refused"
  "resume: a failed run keeps its finished units and says so, a resume runs the others|failed"
  "resume: the interrupted run's result files are replaced, a partial plot is not left behind|outputs"
  "resume: a sweep interrupted in a point and resumed writes the files of an uninterrupted sweep|sweep")
foreach(t ${lida_resume_tests})
  string(REPLACE "|" ";" parts "${t}")
  list(GET parts 0 name)
  list(GET parts 1 case)
  add_test(NAME "${name}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_tests.sh ${case})
  set_tests_properties("${name}" PROPERTIES TIMEOUT 120 PROCESSORS 2 ENVIRONMENT
    "LIDA=$<TARGET_FILE:lida>;FIXTURE=$<TARGET_FILE:lida_experiment_fixture>;WORK=${CMAKE_CURRENT_BINARY_DIR}/resume-work")
endforeach()
