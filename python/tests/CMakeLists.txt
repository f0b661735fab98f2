# The lida package's pytest tests (python3-pytest), one ctest test per file, run with the
# interpreter the package was built for and the package of the build tree.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, pandas" RESULT_VARIABLE lida_pytest_missing
                OUTPUT_QUIET ERROR_QUIET)
if(lida_pytest_missing)
  message(STATUS "lida Python package: its tests are not registered (${Python_EXECUTABLE} has no pytest or pandas: python3-pytest python3-pandas)")
  return()
endif()

set(lida_python_test_env
    PYTHONPATH=${CMAKE_BINARY_DIR}/python
    PYTHONDONTWRITEBYTECODE=1
    LIDA_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    LIDA_BIN=$<TARGET_FILE:lida>)
foreach(name agent errors experiment cli_identical sweep threads_and_signals examples)
  add_test(NAME python.${name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${lida_python_test_env}" TIMEOUT 120)
endforeach()
