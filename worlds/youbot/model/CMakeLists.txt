# The youBot arm's model without a physics engine: the URDF reader, the link tree's kinematics
# and mass properties (ArmModel), forward and inverse kinematics of the arm and its tip
# (ArmKinematics), the world's parameter structs with their defaults (WorldConfig) and the
# scripted reach-grasp-lift plan. The Bullet world (lida_youbot) and the lifting agent's
# sensory-motor system (lida.lift_sms) both build on it; it must not include or link Bullet
# (ctest layers.youbot_model_without_bullet).
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

add_library(lida_youbot_model
  src/arm_model.cpp
  src/body_schema.cpp
  src/config.cpp
  src/kinematics.cpp
  src/probe_plan.cpp
  src/urdf_lookup.cpp)
add_library(lida::youbot_model ALIAS lida_youbot_model)
target_include_directories(lida_youbot_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lida_youbot_model PUBLIC Eigen3::Eigen PRIVATE PkgConfig::URDFDOM)
target_compile_definitions(lida_youbot_model PRIVATE LIDA_YOUBOT_DEFAULT_URDF="${LIDA_YOUBOT_URDF}")
lida_target_defaults(lida_youbot_model)
