# Distributed experiment runs (`lida experiment --mpi`, docs/cluster.md): outputs of 1, 2 and 3
# ranks compared byte for byte with a single process, a failing unit on one rank, a
# configuration error, an interrupt, a SIGTERM to one rank, a stopped rank, a stopped rank 0, a
# rank stopped before MPI_Init, a short rank timeout. Each test starts `mpirun` (a shell script drives it).
if(NOT TARGET lida)
  return()
endif()

if(NOT LIDA_WITH_MPI)
  # Without MPI, --mpi is a usage error with a clear message.
  add_test(NAME "mpi: --mpi without an MPI build exits 2"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_tests.sh no-mpi)
  set_tests_properties("mpi: --mpi without an MPI build exits 2" PROPERTIES
    TIMEOUT 60
    ENVIRONMENT "LIDA=$<TARGET_FILE:lida>;LIDA_SOURCE_DIR=${PROJECT_SOURCE_DIR};WORK=${CMAKE_CURRENT_BINARY_DIR}/work")
  return()
endif()

if(NOT TARGET lida_experiment_fixture)
  message(STATUS "tests/mpi: the failure tests need tests/experiment's fixture plugin; skipped")
  return()
endif()

find_package(MPI REQUIRED COMPONENTS CXX)
# Open MPI refuses to run as root and to start more ranks than cores unless told; CI runs as
# root on 2 cores.
set(lida_mpi_flags "")
execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE lida_mpi_version ERROR_QUIET)
if(lida_mpi_version MATCHES "Open MPI|OpenRTE")
  set(lida_mpi_flags "--oversubscribe --allow-run-as-root")
endif()

set(lida_mpi_env
  "LIDA=$<TARGET_FILE:lida>"
  "LIDA_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "FIXTURE=$<TARGET_FILE:lida_experiment_fixture>"
  "MPIEXEC=${MPIEXEC_EXECUTABLE}"
  "MPIEXEC_FLAGS=${lida_mpi_flags}"
  "WORK=${CMAKE_CURRENT_BINARY_DIR}/work")

# name | script case | timeout (s)
set(lida_mpi_tests
  "mpi: 1, 2 and 3 ranks write the bytes of a single process|same-bytes|300"
  "mpi: a unit failing on rank 1 ends every rank with exit 1|fail-rank1|90"
  "mpi: units failing on every rank end the job with exit 1|fail-all|90"
  "mpi: a configuration error is reported once and every rank exits 2|config-error|90"
  "mpi: Ctrl-C on rank 0 stops every rank, keeps the completed trials, exit 130|interrupt|90"
  "mpi: a stopped rank is given up on within --rank-timeout, the completed trials kept, exit 1|stopped-rank|150"
  "mpi: SIGTERM to one rank ends every rank with exit 143, the completed trials kept|sigterm-one-rank|150"
  "mpi: a stopped rank 0 is given up on by the others within --rank-timeout, exit 1|stopped-rank0|90"
  "mpi: a rank stopped before MPI_Init ends the job within --rank-timeout, exit 1|init-timeout|60"
  "mpi: rank 0's writing and plots are not taken for silence (--rank-timeout 1)|short-timeout|150")
foreach(t ${lida_mpi_tests})
  string(REPLACE "|" ";" parts "${t}")
  list(GET parts 0 name)
  list(GET parts 1 case)
  list(GET parts 2 timeout)
  add_test(NAME "${name}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_tests.sh ${case})
  set_tests_properties("${name}" PROPERTIES TIMEOUT ${timeout} PROCESSORS 2 ENVIRONMENT "${lida_mpi_env}")
endforeach()
