lida_add_module(kalman_sms SOURCES kalman_sms.cpp INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include
  LIBS lida_mod_sensory_motor lida_mod_eta lida_estimation lida_hand1d)
