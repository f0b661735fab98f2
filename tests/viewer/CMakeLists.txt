# The viewer: its trace reader, its page and `lida view` (Catch2).
if(NOT TARGET lida_viewer)
  return()
endif()

add_executable(lida_viewer_tests test_view.cpp)
target_link_libraries(lida_viewer_tests PRIVATE lida_cli_lib lida_catch_main)
lida_target_defaults(lida_viewer_tests)
catch_discover_tests(lida_viewer_tests TEST_PREFIX "viewer: ")

