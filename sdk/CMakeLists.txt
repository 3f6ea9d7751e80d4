# The SDK: the public headers a plugin includes, and the small shared library behind them
# (manifolds, SO(3) math, time formatting, parameter declarations and their validation, the
# interfaces' key functions so that their type information is unique across libraries).
file(GLOB_RECURSE VILOG_SDK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(vilog_sdk SHARED ${VILOG_SDK_SOURCES})
add_library(vilog::sdk ALIAS vilog_sdk)
set_target_properties(vilog_sdk PROPERTIES
  OUTPUT_NAME vilog_sdk EXPORT_NAME sdk VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(vilog_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vilog_sdk
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE vilog_compile_options)
target_compile_features(vilog_sdk PUBLIC cxx_std_17)

include(VilogAddPlugin)

install(TARGETS vilog_sdk EXPORT vilogTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/vilog DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT vilogTargets NAMESPACE vilog:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vilog)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/vilogConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vilogConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vilog
  PATH_VARS VILOG_INSTALL_PLUGIN_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vilogConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/vilogConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/vilogConfigVersion.cmake
  cmake/VilogAddPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vilog)
