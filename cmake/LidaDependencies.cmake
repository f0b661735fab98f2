# Every dependency comes from a Debian 12 package (tools/setup.sh installs them).
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
if(LIDA_BUILD_FRAMEWORK)
  find_package(yaml-cpp REQUIRED)
  find_package(spdlog REQUIRED)
  find_package(fmt REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  # libedit (BSD licence; GNU readline's GPL does not fit lida's MIT licence): line editing
  # and history at the step prompt.
  pkg_check_modules(LIBEDIT REQUIRED IMPORTED_TARGET libedit)
  # cpp-httplib (MIT; maintained; SSE through its chunked content provider): the live view's
  # HTTP server (lida run --view).
  pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
endif()
if(LIDA_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(Catch)
endif()
