# The sparse distributed memory library on its own: no framework, no module.
add_executable(lida_sdm_tests test_sdm.cpp test_label_codec.cpp)
target_link_libraries(lida_sdm_tests PRIVATE lida::sdm lida_catch_main)
lida_target_defaults(lida_sdm_tests)
catch_discover_tests(lida_sdm_tests TEST_PREFIX "sdm.")

# `lida bench sdm` prints its rates (docs/performance.md).
if(TARGET lida)
  add_test(NAME sdm.bench_command COMMAND lida bench sdm --locations 200 --bits 128 --ops 50)
  set_tests_properties(sdm.bench_command PROPERTIES
    PASS_REGULAR_EXPRESSION "^writes_per_s=[0-9]+ reads_per_s=[0-9]+ locations=200 bits=128 ops=50 mean_active=")
endif()
