# The include rules of cmake/layers.txt, one ctest per rule: layers.<name>.
set(lida_layers_script ${PROJECT_SOURCE_DIR}/cmake/LidaCheckLayers.cmake)
set(lida_layers_rules ${PROJECT_SOURCE_DIR}/cmake/layers.txt)
file(STRINGS ${lida_layers_rules} lida_layer_rules REGEX "^[^#].*\\|.*\\|")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${lida_layers_rules})
foreach(line IN LISTS lida_layer_rules)
  string(REGEX MATCH "^([^|]*)\\|" _ "${line}")
  string(STRIP "${CMAKE_MATCH_1}" rule)
  add_test(NAME layers.${rule}
    COMMAND ${CMAKE_COMMAND} -DLIDA_LAYERS_ROOT=${PROJECT_SOURCE_DIR} -DLIDA_LAYERS_RULES=${lida_layers_rules}
            -DLIDA_LAYERS_RULE=${rule} -P ${lida_layers_script})
endforeach()

# The check itself: on a tree with a world that includes an estimator it names the file, the
# include and the rule's prefix, and leaves the kernel include alone.
add_test(NAME layers.check_names_a_forbidden_include
  COMMAND ${CMAKE_COMMAND} -DLIDA_LAYERS_ROOT=${CMAKE_CURRENT_SOURCE_DIR}/fixture -DLIDA_LAYERS_RULES=${lida_layers_rules}
          -DLIDA_LAYERS_RULE=worlds_not_modules -P ${lida_layers_script})
set_tests_properties(layers.check_names_a_forbidden_include PROPERTIES
  PASS_REGULAR_EXPRESSION
  "layers.worlds_not_modules: forbidden includes under worlds:.*\n    worlds/demo/world.hpp: #include lida/estimation/kalman_filter.hpp \\(forbidden: lida/estimation/\\)\n"
  FAIL_REGULAR_EXPRESSION "lida/world.hpp")

# What a target links, all the way down (its own libraries and theirs), as target names; plain
# library files and flags are left out.
function(lida_transitive_links target out)
  set(seen "")
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    get_target_property(type ${t} TYPE)
    set(libs "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(own ${t} LINK_LIBRARIES)
      if(own)
        list(APPEND libs ${own})
      endif()
    endif()
    get_target_property(iface ${t} INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND libs ${iface})
    endif()
    foreach(l IN LISTS libs)
      string(REGEX REPLACE "^\\$<(LINK_ONLY|BUILD_INTERFACE):(.*)>$" "\\2" l "${l}")
      if(TARGET ${l})
        get_target_property(aliased ${l} ALIASED_TARGET)
        if(aliased)
          set(l ${aliased})
        endif()
        list(APPEND todo ${l})
      elseif(l MATCHES "::" AND NOT l IN_LIST seen)
        # An imported target of another directory's scope (e.g. pkg_check_modules there):
        # named, though its own links cannot be followed from here.
        list(APPEND seen ${l})
      endif()
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# Neither the youBot's model nor the lifting agent's sensory-motor system links Bullet; the
# Bullet world does (which shows the walk finds it).
if(TARGET lida_youbot)
  lida_transitive_links(lida_youbot links)
  list(JOIN links " " links_text)
  add_test(NAME layers.lida_youbot_links_bullet COMMAND ${CMAKE_COMMAND} -E echo "lida_youbot links: ${links_text}")
  set_tests_properties(layers.lida_youbot_links_bullet PROPERTIES PASS_REGULAR_EXPRESSION "PkgConfig::BULLET")
endif()
foreach(t lida_youbot_model lida_mod_lift_sms)
  if(TARGET ${t})
    lida_transitive_links(${t} links)
    list(JOIN links " " links_text)
    add_test(NAME layers.${t}_links_no_bullet
      COMMAND ${CMAKE_COMMAND} -E echo "${t} links: ${links_text}")
    set_tests_properties(layers.${t}_links_no_bullet PROPERTIES
      PASS_REGULAR_EXPRESSION "links: ${t}( |$)" FAIL_REGULAR_EXPRESSION "BULLET|lida_youbot( |$)")
  endif()
endforeach()
