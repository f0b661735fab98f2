# Dong, Franklin & Agrawal (2015), experiments 1 and 2, as an experiment protocol (type `dong2015`),
# one source per job: the trial runner, the aggregation, the checks, the outputs, the registration.
lida_add_module(dong2015
  SOURCES src/trials.cpp src/analysis.cpp src/checks.cpp src/outputs.cpp src/register.cpp
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include)

# Its plot script, for an installed lida (the runner looks in share/lida/plots).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plots/dong2015.py DESTINATION ${CMAKE_INSTALL_DATADIR}/lida/plots)
