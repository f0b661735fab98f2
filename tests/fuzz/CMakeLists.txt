# Fuzz targets for the loaders of agent, experiment and sweep files (docs/testing.md, "Fuzzing").
# With -DLIDA_FUZZ=ON (clang): one libFuzzer target per loader, lida_fuzz_<loader>, and its seed
# corpus copied from config/ into the build folder at build time. In every build: one ctest per
# loader that runs tests/fuzz/regressions/<loader> and the same config/ files through the same
# target code once (lida_fuzz_replay_<loader>, with a plain main; no libFuzzer needed).
if(NOT TARGET lida_builtins OR NOT TARGET lida_experiment)
  return()
endif()

add_library(lida_fuzz_loaders STATIC loaders.cpp)
target_link_libraries(lida_fuzz_loaders PUBLIC lida_builtins lida::experiment)
target_compile_definitions(lida_fuzz_loaders PRIVATE LIDA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lida_target_defaults(lida_fuzz_loaders)

# loader | its enumerator | the config/ folder of its seeds
set(lida_fuzz_loaders_list "agent|kAgent|agents" "experiment|kExperiment|experiments" "sweep|kSweep|sweeps")
foreach(entry ${lida_fuzz_loaders_list})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 loader)
  list(GET parts 1 enumerator)
  list(GET parts 2 seeds)
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${loader})
  set(targets lida_fuzz_replay_${loader})
  add_executable(lida_fuzz_replay_${loader} fuzz_target.cpp replay_main.cpp)
  set(inputs ${PROJECT_SOURCE_DIR}/config/${seeds})
  if(EXISTS ${regressions})
    list(PREPEND inputs ${regressions})
  endif()
  add_test(NAME "fuzz: the ${loader} loader takes its regression inputs and config/${seeds} cleanly"
           COMMAND lida_fuzz_replay_${loader} ${inputs})
  if(LIDA_FUZZ)
    set(target lida_fuzz_${loader})
    list(APPEND targets ${target})
    add_executable(${target} fuzz_target.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${loader})
    file(GLOB seed_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/${seeds}/*.yaml)
    add_custom_command(TARGET ${target} POST_BUILD
      COMMAND ${CMAKE_COMMAND} -E make_directory ${corpus}
      COMMAND ${CMAKE_COMMAND} -E copy_if_different ${seed_files} ${corpus}
      COMMENT "Seed corpus of ${target} from config/${seeds}"
      VERBATIM)
  endif()
  foreach(target ${targets})
    target_compile_definitions(${target} PRIVATE LIDA_FUZZ_LOADER=${enumerator})
    target_link_libraries(${target} PRIVATE lida_fuzz_loaders)
    lida_target_defaults(${target})
  endforeach()
endforeach()
