# The experiment machinery beside the kernel (docs/architecture.md): experiment and sweep files,
# the unit runner, result files, progress, plot scripts and the distribution of units over MPI.
# It uses the kernel (lida::framework) and nothing above it; the kernel knows nothing of it.
add_library(lida_experiment SHARED
  src/distributed.cpp
  src/experiment_file.cpp
  src/mpi_runner.cpp
  src/output_dir.cpp
  src/output_lock.cpp
  src/plot_scripts.cpp
  src/process.cpp
  src/progress.cpp
  src/runner.cpp
  src/summary_path.cpp
  src/unit_store.cpp
  src/sweep.cpp
  src/sweep_file.cpp
  src/trial_traces.cpp
)
add_library(lida::experiment ALIAS lida_experiment)
set_target_properties(lida_experiment PROPERTIES OUTPUT_NAME lida_experiment EXPORT_NAME experiment)
target_include_directories(lida_experiment PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lida_experiment PUBLIC lida::framework)
lida_target_defaults(lida_experiment)
# MPI stays private to the library (only src/distributed.cpp includes mpi.h), so nothing that
# links it, in tree or installed, needs MPI's headers.
if(LIDA_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(lida_experiment PRIVATE MPI::MPI_CXX)
  target_compile_definitions(lida_experiment PRIVATE LIDA_WITH_MPI=1)
endif()

install(TARGETS lida_experiment EXPORT lidaTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/lida DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The sweep's plot script, for an installed lida (plot_script_dirs() looks in share/lida/plots).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plots/sweep.py DESTINATION ${CMAKE_INSTALL_DATADIR}/lida/plots)
