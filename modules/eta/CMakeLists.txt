# η policies of the estimating sensory-motor systems.
#   lida::eta_policy  the interface a policy implements (lida/eta/policy.hpp, header-only),
#                     installed and exported for plugins (agents/demo/eta_plugin)
#   lida_mod_eta      the built-in policies, registered as `lida.eta_policy` extensions, and the
#                     selection lida.kalman_sms and lida.lift_sms share (lida/eta/selection.hpp)
if(NOT TARGET lida_framework)
  return()
endif()
add_library(lida_eta_policy INTERFACE)
add_library(lida::eta_policy ALIAS lida_eta_policy)
set_target_properties(lida_eta_policy PROPERTIES EXPORT_NAME eta_policy)
target_include_directories(lida_eta_policy INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lida_eta_policy INTERFACE lida::framework)
install(TARGETS lida_eta_policy EXPORT lidaTargets)

lida_add_module(eta
  SOURCES src/builtin_policies.cpp src/selection.cpp
  LIBS lida_eta_policy lida_estimation)
