# The viewer: its trace reader, its page and `lida view` (Catch2), and the page in a real
# browser (pytest + Selenium + Debian's chromium and chromium-driver; test_page.py).
if(NOT TARGET lida_viewer)
  return()
endif()

add_executable(lida_viewer_tests test_view.cpp)
target_link_libraries(lida_viewer_tests PRIVATE lida_cli_lib lida_catch_main)
lida_target_defaults(lida_viewer_tests)
catch_discover_tests(lida_viewer_tests TEST_PREFIX "viewer: ")

# The browser tests need Debian's python3 with pytest and selenium, chromium and chromedriver;
# without one of them they are left out (and configure says so).
set(lida_viewer_python /usr/bin/python3)
set(lida_viewer_browser_missing "")
if(NOT EXISTS ${lida_viewer_python})
  set(lida_viewer_browser_missing "${lida_viewer_python}")
else()
  execute_process(COMMAND ${lida_viewer_python} -c "import pytest, selenium" RESULT_VARIABLE lida_viewer_py_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT lida_viewer_py_rc EQUAL 0)
    set(lida_viewer_browser_missing "python3-pytest or python3-selenium")
  endif()
endif()
foreach(tool /usr/bin/chromium /usr/bin/chromedriver)
  if(NOT EXISTS ${tool})
    list(APPEND lida_viewer_browser_missing ${tool})
  endif()
endforeach()
if(lida_viewer_browser_missing)
  message(STATUS "viewer browser tests left out: missing ${lida_viewer_browser_missing} (tools/setup.sh installs them)")
  return()
endif()
foreach(test loads_without_console_errors one_cycle_per_broadcast clicking_a_cycle_shows_its_winner
             the_url_selects_a_cycle a_version_1_trace_opens moving_the_scrubber_moves_the_arm
             play_advances_the_tick_and_pause_stops_it lida_view_screenshot_draws_the_replay
             episodic_recall_and_learning_are_shown)
  add_test(NAME viewer.browser.${test}
    COMMAND ${lida_viewer_python} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_page.py -k test_${test})
  set_tests_properties(viewer.browser.${test} PROPERTIES TIMEOUT 60
    ENVIRONMENT "LIDA_BINARY=$<TARGET_FILE:lida>;LIDA_SOURCE_DIR=${PROJECT_SOURCE_DIR};LIDA_SCREENSHOT_DEFAULT=${CMAKE_CURRENT_BINARY_DIR}/screenshots;PYTHONDONTWRITEBYTECODE=1")
endforeach()
