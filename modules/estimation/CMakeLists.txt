# Header-only estimator: modified Kalman filter, learning rate, memory of errors, eta policies.
add_library(lida_estimation INTERFACE)
add_library(lida::estimation ALIAS lida_estimation)
target_include_directories(lida_estimation INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lida_estimation INTERFACE Eigen3::Eigen)
target_compile_features(lida_estimation INTERFACE cxx_std_17)
# Installed (headers by modules/CMakeLists.txt) and exported as lida::estimation for plugins.
set_target_properties(lida_estimation PROPERTIES EXPORT_NAME estimation)
install(TARGETS lida_estimation EXPORT lidaTargets)
