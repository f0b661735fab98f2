# 1-D point-mass hand (Wolpert, Ghahramani & Jordan 1995).

# The hand's dynamics (m ẍ = u − b ẋ, discretised exactly): the model both the simulated hand
# and an agent's internal model of it (modules/kalman_sms) are built on.
add_library(lida_hand1d_model model/src/hand_dynamics.cpp)
add_library(lida::hand1d_model ALIAS lida_hand1d_model)
target_include_directories(lida_hand1d_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/model/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lida_hand1d_model PUBLIC Eigen3::Eigen)
target_compile_features(lida_hand1d_model PUBLIC cxx_std_17)
lida_target_defaults(lida_hand1d_model)

# The simulated hand: motor and sensor noise on the dynamics.
add_library(lida_hand1d src/point_mass_hand.cpp)
add_library(lida::hand1d ALIAS lida_hand1d)
target_include_directories(lida_hand1d PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lida_hand1d PUBLIC lida_hand1d_model)
target_compile_features(lida_hand1d PUBLIC cxx_std_17)
lida_target_defaults(lida_hand1d)

# The world adapter needs the framework (LIDA_BUILD_FRAMEWORK=ON).
if(TARGET lida_framework)
  add_subdirectory(adapter)
endif()
