# The agent's internal model of the 1-D hand: the Kalman filter's model from the believed body
# (no framework; the duration experiment of tests/hand1d uses it too).
add_library(lida_kalman_sms_model internal_model.cpp)
add_library(lida::kalman_sms_model ALIAS lida_kalman_sms_model)
target_include_directories(lida_kalman_sms_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lida_kalman_sms_model PUBLIC lida_estimation lida_hand1d_model)
lida_target_defaults(lida_kalman_sms_model)

lida_add_module(kalman_sms SOURCES kalman_sms.cpp INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include
  LIBS lida_mod_sensory_motor lida_mod_eta lida_estimation lida_kalman_sms_model)
