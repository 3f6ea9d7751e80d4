# The culling policies: their classes linked in from the plugins' object libraries (not the
# plugin registration), plus a load test of the three built plugin libraries through Boost.DLL.
set(VILOG_POLICY_PLUGIN_DIR ${PROJECT_SOURCE_DIR}/plugins)
vilog_add_test(test_policies
  SOURCES
    chi2_policy_test.cpp
    keep_all_policy_test.cpp
    schedule_policy_test.cpp
    policy_plugins_load_test.cpp
    chi2_in_graph_test.cpp
    chain_policy_test.cpp
  LIBRARIES vilog_plugin_chi2_objects vilog_plugin_keep_all_objects vilog_plugin_schedule_objects
            vilog_conformance Boost::filesystem ${CMAKE_DL_LIBS})
target_include_directories(test_policies PRIVATE ${VILOG_POLICY_PLUGIN_DIR})
add_dependencies(test_policies vilog_plugin_chi2 vilog_plugin_keep_all vilog_plugin_schedule)
