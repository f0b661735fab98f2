add_executable(lida_hand1d_tests
  test_hand_dynamics.cpp
  test_point_mass_hand.cpp
  test_duration_experiment.cpp
  duration_experiment.cpp
  force_profile.cpp)
target_link_libraries(lida_hand1d_tests PRIVATE lida_hand1d lida_kalman_sms_model lida_catch_main)
lida_target_defaults(lida_hand1d_tests)
catch_discover_tests(lida_hand1d_tests TEST_PREFIX "hand1d.")
