# The kernel: a static library with everything but main(), and the `vilog` program.
# Sources are globbed per folder (one concept a file); app/ holds the program's subcommands.
file(GLOB_RECURSE VILOG_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER VILOG_KERNEL_SOURCES EXCLUDE REGEX "/src/app/")
file(GLOB VILOG_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/app/*.cpp)

add_library(vilog_kernel STATIC ${VILOG_KERNEL_SOURCES})
target_include_directories(vilog_kernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(vilog_kernel PUBLIC
  VILOG_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${VILOG_INSTALL_PLUGIN_DIR}"
  VILOG_INSTALL_PLUGIN_DIR_FROM_BIN="../${VILOG_INSTALL_PLUGIN_DIR}"
  VILOG_BUILD_PLUGIN_DIR="${VILOG_PLUGIN_OUTPUT_DIR}"
  VILOG_BUILD_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
target_link_libraries(vilog_kernel
  PUBLIC vilog_sdk Ceres::ceres Boost::filesystem Boost::boost spdlog::spdlog yaml-cpp
         ${GeographicLib_LIBRARIES} Threads::Threads ${CMAKE_DL_LIBS}
  PRIVATE vilog_compile_options)
target_include_directories(vilog_kernel PUBLIC ${GeographicLib_INCLUDE_DIRS})

add_executable(vilog ${VILOG_APP_SOURCES})
target_link_libraries(vilog PRIVATE vilog_kernel vilog_conformance CLI11::CLI11 vilog_compile_options)
install(TARGETS vilog RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
