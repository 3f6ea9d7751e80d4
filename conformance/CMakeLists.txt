# The conformance kit (DESIGN.md, "Conformance kit"): named checks a plugin library must pass,
# run on every plugin in CI, by `vilog check-plugin`, and by an out-of-tree plugin's own tests.
# It runs plugins through the kernel (the plugin host, the run assembly, the graph manager, the
# registry's manifolds for Ceres' GradientChecker), so it lives beside the kernel, not in sdk/:
# the SDK depends on nothing of the kernel.
#
#   include/vilog/conformance/   the public headers (plugin_checker.h, report.h, export.h):
#                                installed; they include nothing of the kernel.
#   internal/vilog/conformance/  the individual checks, which take kernel types (the state
#                                registry, the plugin host): for this build's tests only.
#   src/                         the implementation.
#
# Targets: the kit's sources are compiled once (vilog_conformance_objects, hidden symbols), into
#   vilog_conformance         a static library with the internal headers, for the `vilog`
#                             program and the in-tree tests;
#   vilog_conformance_shared  libvilog_conformance.so, installed as vilog::conformance with the
#                             SDK's CMake package: the kit and its own copy of the kernel, which
#                             stays hidden (only the VILOG_CONFORMANCE_API functions and Report
#                             are exported).
file(GLOB VILOG_CONFORMANCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(vilog_conformance_objects OBJECT ${VILOG_CONFORMANCE_SOURCES})
target_include_directories(vilog_conformance_objects
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/internal
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vilog_conformance_objects
  PUBLIC vilog_kernel
  PRIVATE vilog_compile_options Boost::filesystem ${CMAKE_DL_LIBS})
set_target_properties(vilog_conformance_objects PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

add_library(vilog_conformance STATIC $<TARGET_OBJECTS:vilog_conformance_objects>)
target_include_directories(vilog_conformance PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/internal)
target_link_libraries(vilog_conformance PUBLIC vilog_kernel Boost::filesystem ${CMAKE_DL_LIBS})

add_library(vilog_conformance_shared SHARED $<TARGET_OBJECTS:vilog_conformance_objects>)
add_library(vilog::conformance ALIAS vilog_conformance_shared)
set_target_properties(vilog_conformance_shared PROPERTIES
  OUTPUT_NAME vilog_conformance EXPORT_NAME conformance
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(vilog_conformance_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The kernel (a static library) is linked in whole where needed and its symbols are not
# exported (--exclude-libs): a program that loads the kit sees only the kit's public API.
target_link_libraries(vilog_conformance_shared
  PUBLIC vilog_sdk
  PRIVATE vilog_kernel Boost::filesystem ${CMAKE_DL_LIBS})
target_link_options(vilog_conformance_shared PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)

install(TARGETS vilog_conformance_shared EXPORT vilogTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/vilog DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
