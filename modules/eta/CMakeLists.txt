# η policies of the estimating sensory-motor systems: the interface a policy implements
# (header-only, for plugins), the built-in policies registered as `lida.eta_policy`
# extensions, and the selection both lida.kalman_sms and lida.lift_sms use.
lida_add_module(eta
  SOURCES src/builtin_policies.cpp src/selection.cpp
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include
  LIBS lida_estimation)
