# Warning and sanitizer flags shared by every target of the project.
add_library(lida_warnings INTERFACE)
target_compile_options(lida_warnings INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 reports a false -Wrestrict inside libstdc++'s std::string concatenation at -O2 and
# above (GCC bug 105329, fixed in GCC 13); it points into the standard library, not at us.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(lida_warnings INTERFACE -Wno-restrict)
endif()
if(LIDA_WERROR)
  target_compile_options(lida_warnings INTERFACE -Werror)
endif()

if(LIDA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer (tests/fuzz): every library instrumented for coverage and checked by ASan and UBSan;
# the fuzz targets add -fsanitize=fuzzer (libFuzzer's main).
if(LIDA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LIDA_FUZZ=ON needs clang's libFuzzer, and the C++ compiler is ${CMAKE_CXX_COMPILER_ID}: "
                        "configure a fresh build folder with -DCMAKE_CXX_COMPILER=clang++ "
                        "(Debian: apt-get install clang libclang-rt-14-dev)")
  endif()
  if(LIDA_SANITIZE)
    message(FATAL_ERROR "LIDA_FUZZ=ON has its own sanitizers: leave LIDA_SANITIZE off")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# lida_target_defaults(<target>): warnings for a target the project owns.
function(lida_target_defaults target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:lida_warnings>)
endfunction()
