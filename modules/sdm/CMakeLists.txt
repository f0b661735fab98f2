# Sparse distributed memory (Kanerva 1988): bit vectors, hard locations, read, write and
# iterated read. A library of its own, below everything: it includes no other project header
# (cmake/layers.txt, rule sdm_alone) and links nothing but the standard library.
add_library(lida_sdm STATIC src/sdm.cpp src/label_codec.cpp)
add_library(lida::sdm ALIAS lida_sdm)
target_include_directories(lida_sdm PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(lida_sdm PUBLIC cxx_std_20)
lida_target_defaults(lida_sdm)
# Installed (headers by modules/CMakeLists.txt) and exported as lida::sdm for plugins.
set_target_properties(lida_sdm PROPERTIES EXPORT_NAME sdm POSITION_INDEPENDENT_CODE ON)
install(TARGETS lida_sdm EXPORT lidaTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
