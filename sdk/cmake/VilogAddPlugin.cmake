# vilog_add_plugin(<target> [SOURCES <files...>] [OBJECTS <object libraries...>]
#                  [LIBRARIES <libs...>] [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
#
# Builds a vilog plugin: a MODULE library loaded at run time with Boost.DLL. Symbols are hidden
# (only the descriptor and the factory the SDK's VILOG_REGISTER_PLUGIN exports are visible) and
# -fno-gnu-unique keeps glibc able to unload the library. Links the SDK, nothing of the kernel.
# OBJECTS are object libraries made with vilog_add_plugin_objects(): their object files go into
# the plugin as they are, so tests that link the same object library test the very code the
# plugin ships, compiled once.
#
# vilog_add_plugin_objects(<target> SOURCES <files...> [LIBRARIES <libs...>])
#
# A plugin's classes (everything but its VILOG_REGISTER_PLUGIN) as one OBJECT library, compiled
# once with the settings a plugin needs: position-independent, hidden symbols, -fno-gnu-unique,
# the SDK. The SDK and LIBRARIES are usage requirements (PUBLIC): what you add to the target with
# target_include_directories(<target> PUBLIC ...) or target_compile_definitions(<target> PUBLIC
# ...) reaches the plugin and every test that links it. Linking the object library puts its
# object files into a test program, which then calls the classes directly:
#
#   vilog_add_plugin_objects(my_policy_objects SOURCES src/my_policy.cpp)
#   target_include_directories(my_policy_objects PUBLIC src)
#   vilog_add_plugin(my_policy SOURCES src/plugin.cpp OBJECTS my_policy_objects)
#   add_executable(my_policy_test test/my_policy_test.cpp)
#   target_link_libraries(my_policy_test PRIVATE my_policy_objects GTest::gtest_main)

# The compile settings every object that ends up in a plugin is built with.
function(_vilog_plugin_compile_settings target)
  if(TARGET vilog_compile_options)
    target_link_libraries(${target} PRIVATE vilog_compile_options)
  endif()
  set_target_properties(${target} PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE -fno-gnu-unique)
endfunction()

function(_vilog_sdk_target out)
  if(TARGET vilog_sdk)
    set(${out} vilog_sdk PARENT_SCOPE)
  else()
    set(${out} vilog::sdk PARENT_SCOPE)
  endif()
endfunction()

function(vilog_add_plugin_objects target)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${target} OBJECT ${ARG_SOURCES})
  _vilog_sdk_target(sdk)
  target_link_libraries(${target} PUBLIC ${sdk} ${ARG_LIBRARIES})
  _vilog_plugin_compile_settings(${target})
endfunction()

function(vilog_add_plugin target)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;OBJECTS;LIBRARIES" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  _vilog_sdk_target(sdk)
  target_link_libraries(${target} PRIVATE ${sdk} ${ARG_OBJECTS} ${ARG_LIBRARIES})
  _vilog_plugin_compile_settings(${target})
  set_target_properties(${target} PROPERTIES PREFIX "lib")
  target_link_options(${target} PRIVATE -Wl,--no-undefined)
  # Export only the two symbols the plugin host reads. Without this, weak C++ template
  # instantiations (std:: templates keep default visibility despite -fvisibility=hidden) can
  # interpose on a NODELETE library's own copies (GeographicLib holds STB_GNU_UNIQUE symbols),
  # which makes glibc keep the plugin loaded for ever.
  # file(CONFIGURE) rewrites the script only when its text changes: a re-configure does not
  # relink every plugin.
  set(version_script ${CMAKE_CURRENT_BINARY_DIR}/${target}.map)
  file(CONFIGURE OUTPUT ${version_script}
    CONTENT "{\n  global: vilog_plugin_descriptor; vilog_create_plugin;\n  local: *;\n};\n")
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
