# vilog_add_plugin(<target> SOURCES <files...> [LIBRARIES <libs...>] [OUTPUT_DIRECTORY <dir>]
#                  [NO_INSTALL])
#
# Builds a vilog plugin: a MODULE library loaded at run time with Boost.DLL. Symbols are hidden
# (only the descriptor and the factory the SDK's VILOG_REGISTER_PLUGIN exports are visible) and
# -fno-gnu-unique keeps glibc able to unload the library. Links the SDK, nothing of the kernel.
function(vilog_add_plugin target)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET vilog_sdk)
    target_link_libraries(${target} PRIVATE vilog_sdk)
  else()
    target_link_libraries(${target} PRIVATE vilog::sdk)
  endif()
  if(TARGET vilog_compile_options)
    target_link_libraries(${target} PRIVATE vilog_compile_options)
  endif()
  target_link_libraries(${target} PRIVATE ${ARG_LIBRARIES})
  set_target_properties(${target} PROPERTIES
    PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_compile_options(${target} PRIVATE -fno-gnu-unique)
  target_link_options(${target} PRIVATE -Wl,--no-undefined)
  # Export only the two symbols the plugin host reads. Without this, weak C++ template
  # instantiations (std:: templates keep default visibility despite -fvisibility=hidden) can
  # interpose on a NODELETE library's own copies (GeographicLib holds STB_GNU_UNIQUE symbols),
  # which makes glibc keep the plugin loaded for ever.
  set(version_script ${CMAKE_CURRENT_BINARY_DIR}/${target}.map)
  file(WRITE ${version_script}
    "{\n  global: vilog_plugin_descriptor; vilog_create_plugin;\n  local: *;\n};\n")
  target_link_options(${target} PRIVATE -Wl,--version-script=${version_script})
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${version_script})
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  elseif(DEFINED VILOG_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VILOG_PLUGIN_OUTPUT_DIR})
  endif()
  if(NOT ARG_NO_INSTALL AND DEFINED VILOG_INSTALL_PLUGIN_DIR)
    install(TARGETS ${target} LIBRARY DESTINATION ${VILOG_INSTALL_PLUGIN_DIR})
  endif()
endfunction()
