# Every file shipped in config/ passes `lida validate`, its kind told by its keys: one test per
# file, config.validate.<path> (a new file in config/ gets its test at the next configure).
if(NOT TARGET lida)
  return()
endif()

file(GLOB_RECURSE lida_config_files CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/config/*.yaml)
list(SORT lida_config_files)
foreach(f ${lida_config_files})
  add_test(NAME config.validate.${f} COMMAND lida validate ${f} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
