lida_add_module(lift_sms SOURCES lift_sms.cpp INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include
  LIBS lida_mod_sensory_motor lida_mod_eta lida_estimation lida_youbot_model)
