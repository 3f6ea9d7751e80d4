# chi2: the residual-consistency culling policy (D > chi2(confidence, dim), frame rule for V/L).
# Boost.Math is header-only.
vilog_add_plugin(vilog_plugin_chi2
  SOURCES chi2_policy.cpp plugin.cpp
  LIBRARIES Boost::headers)
