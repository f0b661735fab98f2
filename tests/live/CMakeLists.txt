if(NOT TARGET lida_framework)
  return()
endif()
# The live view's HTTP protocol (lida run --view), through cpp-httplib's client against the
# lida binary.
add_executable(lida_live_tests test_live_http.cpp)
target_link_libraries(lida_live_tests PRIVATE lida_catch_main lida::framework PkgConfig::HTTPLIB)
target_compile_definitions(lida_live_tests PRIVATE LIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LIDA_BINARY="$<TARGET_FILE:lida>")
add_dependencies(lida_live_tests lida)
lida_target_defaults(lida_live_tests)
catch_discover_tests(lida_live_tests TEST_PREFIX "live: ")

# The live page in headless Chromium through Selenium (Debian's python3-selenium, chromium and
# chromium-driver): skipped (exit 77) when one of them is missing.
if(EXISTS /usr/bin/python3)
  add_test(NAME "live: the page's next-cycle button advances the run by exactly one cycle, and a closed page lets it end"
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_live_page.py $<TARGET_FILE:lida>
                   ${PROJECT_SOURCE_DIR}/config/agents/demo.yaml)
  set_tests_properties("live: the page's next-cycle button advances the run by exactly one cycle, and a closed page lets it end"
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
else()
  message(STATUS "live page test skipped: no /usr/bin/python3")
endif()
