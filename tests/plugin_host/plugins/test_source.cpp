// A well-formed test plugin of kind source, for the wrong-kind test (asked for as a policy).
#include <string>

#include "vilog/register_plugin.h"

namespace vilog_test {

class EmptySource final : public vilog::SourcePlugin {
 public:
  vilog::ParamSchema parameters() const override { return {}; }
  void configure(const YAML::Node& params, const vilog::PluginContext& context) override {}
  void open(const vilog::SourceContext& context) override {}
  bool next(vilog::Measurement& out) override { return false; }
};

}  // namespace vilog_test

VILOG_REGISTER_PLUGIN(vilog_test::EmptySource, "test_source", "0.3.0",
                      "test plugin: a source with no data")
