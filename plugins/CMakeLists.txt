# One folder a plugin; each folder's CMakeLists calls vilog_add_plugin().
file(GLOB VILOG_PLUGIN_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${VILOG_PLUGIN_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
