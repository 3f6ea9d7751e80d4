# The conformance kit (DESIGN.md, "Conformance kit"): named checks a plugin library must pass,
# run by the tests of every plugin and by `vilog check-plugin`. It loads plugins through the
# kernel's plugin host and checks factors with Ceres' GradientChecker on the kernel's
# manifolds, so it links vilog_kernel (defined after sdk/; CMake resolves the name at generate
# time). Not installed: it is a tool of this build, not part of the plugin SDK.
file(GLOB VILOG_CONFORMANCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(vilog_conformance STATIC ${VILOG_CONFORMANCE_SOURCES})
target_include_directories(vilog_conformance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vilog_conformance
  PUBLIC vilog_kernel
  PRIVATE vilog_compile_options Boost::filesystem ${CMAKE_DL_LIBS})
