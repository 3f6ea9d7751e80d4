// The bad inputs the kit derives from a schema, and the parameter checks on plugins written
// here: one that conforms, and ones whose ConfigError names the wrong key or that accept bad
// values.
#include <algorithm>
#include <memory>

#include <gtest/gtest.h>

#include "vilog/conformance/parameter_checks.h"
#include "vilog/errors.h"

namespace vilog::conformance {
namespace {

ParamSchema testSchema() {
  return {
      ParamSpec::real("rate_hz", "").withDefault("10").greaterThan(0).range(0, 100).greaterThan(0),
      ParamSpec::integer("count", "").required().range(1, 5),
      ParamSpec::string("mode", "").withDefault("fast").oneOf({"fast", "slow"}),
      ParamSpec::vector("lever_arm", 3, "").withDefault("[0, 0, 0]").range(-10, 10),
      ParamSpec::map("noise", "", {ParamSpec::real("sigma", "").withDefault("1").greaterThan(0)}),
      ParamSpec::list("items", "",
                      ParamSpec::map("item", "", {ParamSpec::string("name", "").required()})),
  };
}

const BadParameterCase* findCase(const std::vector<BadParameterCase>& cases, const std::string& kind,
                                 const std::string& key_path, const std::string& text = "") {
  for (const BadParameterCase& c : cases) {
    if (c.kind == kind && c.key_path == key_path && c.description.find(text) != std::string::npos) {
      return &c;
    }
  }
  return nullptr;
}

TEST(BadParameterCases, CoverEveryKindAndRecurse) {
  const YAML::Node example = YAML::Load("{count: 2, items: [{name: a}]}");
  const std::vector<BadParameterCase> cases = badParameterCases(testSchema(), example);
  EXPECT_NE(findCase(cases, "missing", "count"), nullptr);
  EXPECT_EQ(findCase(cases, "missing", "rate_hz"), nullptr);  // has a default
  EXPECT_NE(findCase(cases, "unknown_key", "conformance_unknown_key"), nullptr);
  EXPECT_NE(findCase(cases, "unknown_key", "noise.conformance_unknown_key"), nullptr);
  EXPECT_NE(findCase(cases, "unknown_key", "items[0].conformance_unknown_key"), nullptr);
  EXPECT_NE(findCase(cases, "missing", "items[0].name"), nullptr);
  EXPECT_NE(findCase(cases, "wrong_type", "rate_hz", "not_a_number"), nullptr);
  EXPECT_NE(findCase(cases, "wrong_type", "mode", "{conformance: 1}"), nullptr);
  EXPECT_NE(findCase(cases, "wrong_type", "count", "2.5"), nullptr);
  EXPECT_NE(findCase(cases, "wrong_type", "noise", "not_a_map"), nullptr);
  EXPECT_NE(findCase(cases, "wrong_type", "lever_arm", "4 entries"), nullptr);
  // Just outside the bounds: (0, 100] → 0 (the exclusive bound) and 100.0001; [1, 5] → 0 and 6.
  EXPECT_NE(findCase(cases, "out_of_range", "rate_hz", "= 0 "), nullptr);
  EXPECT_NE(findCase(cases, "out_of_range", "rate_hz", "= 100.0001 "), nullptr);
  EXPECT_NE(findCase(cases, "out_of_range", "count", "= 0 "), nullptr);
  EXPECT_NE(findCase(cases, "out_of_range", "count", "= 6 "), nullptr);
  EXPECT_NE(findCase(cases, "out_of_range", "lever_arm[0]", "= 10.00001 "), nullptr);
  EXPECT_NE(findCase(cases, "out_of_range", "noise.sigma", "= 0 "), nullptr);
  EXPECT_NE(findCase(cases, "not_a_choice", "mode"), nullptr);

  // Each case changes only what it says: applying the missing-count case removes count.
  YAML::Node node = YAML::Clone(example);
  findCase(cases, "missing", "count")->apply(node);
  EXPECT_FALSE(node["count"].IsDefined());
  EXPECT_TRUE(node["items"].IsDefined());
  YAML::Node nested = YAML::Clone(example);
  findCase(cases, "out_of_range", "noise.sigma")->apply(nested);
  EXPECT_EQ(nested["noise"]["sigma"].as<double>(), 0.0);
  EXPECT_EQ(example["noise"].IsDefined(), false);  // the example itself is untouched
}

// A plugin over testSchema() whose configure() has optional faults.
class TestPlugin final : public Plugin {
 public:
  enum class Fault { kNone, kWrongKeyPath, kAcceptsCount, kThrowsOther };
  explicit TestPlugin(Fault fault) : fault_(fault) {}
  ParamSchema parameters() const override { return testSchema(); }
  std::string exampleParameters() const override { return "{count: 2, items: [{name: a}]}"; }
  void configure(const YAML::Node& params, const PluginContext& context) override {
    const int count = params["count"].as<int>();
    if (count < 1 || count > 5) {
      if (fault_ == Fault::kAcceptsCount) return;
      if (fault_ == Fault::kWrongKeyPath) throw ConfigError("count", "1 to 5");
      if (fault_ == Fault::kThrowsOther) throw std::runtime_error("bad count");
      throw ConfigError(context.config_path + ".count", "1 to 5");
    }
    const double rate = params["rate_hz"].as<double>();
    if (!(rate > 0 && rate <= 100)) throw ConfigError(context.config_path + ".rate_hz", "(0, 100]");
    const std::string mode = params["mode"].as<std::string>();
    if (mode != "fast" && mode != "slow") throw ConfigError(context.config_path + ".mode", "fast, slow");
    for (std::size_t i = 0; i < 3; ++i) {
      const double v = params["lever_arm"][i].as<double>();
      if (v < -10 || v > 10) {
        throw ConfigError(context.config_path + ".lever_arm[" + std::to_string(i) + "]", "[-10, 10]");
      }
    }
    if (!(params["noise"]["sigma"].as<double>() > 0)) {
      throw ConfigError(context.config_path + ".noise.sigma", "> 0");
    }
  }

 private:
  Fault fault_;
};

Report run(TestPlugin::Fault fault) {
  ParameterCheckOptions options;
  options.config_path = "sensors.x0";
  options.configure_must_check_values = true;  // the strict check is what these tests probe
  Report report;
  checkParameters([fault] { return std::make_shared<TestPlugin>(fault); }, options, report);
  return report;
}

TEST(CheckParameters, ConformingPluginPasses) {
  const Report report = run(TestPlugin::Fault::kNone);
  EXPECT_TRUE(report.allPassed()) << report.format();
  for (const char* name : {"parameters.example", "parameters.missing", "parameters.unknown_key",
                           "parameters.wrong_type", "parameters.out_of_range",
                           "parameters.not_a_choice", "parameters.configure_checks_values"}) {
    EXPECT_EQ(report.outcomeOf(name), Outcome::kPass) << name << "\n" << report.format();
  }
}

TEST(CheckParameters, WrongKeyPathFails) {
  const Report report = run(TestPlugin::Fault::kWrongKeyPath);
  const CheckResult* result = report.find("parameters.configure_checks_values");
  ASSERT_NE(result, nullptr);
  EXPECT_EQ(result->outcome, Outcome::kFail);
  EXPECT_NE(result->message.find("names 'count', not 'sensors.x0.count'"), std::string::npos)
      << result->message;
}

TEST(CheckParameters, SilentAcceptanceAndOtherExceptionsFail) {
  const Report accepts = run(TestPlugin::Fault::kAcceptsCount);
  EXPECT_EQ(accepts.outcomeOf("parameters.configure_checks_values"), Outcome::kFail);
  EXPECT_NE(accepts.find("parameters.configure_checks_values")->message.find("accepted"),
            std::string::npos);
  EXPECT_EQ(accepts.outcomeOf("parameters.out_of_range"), Outcome::kPass);  // the schema refuses it

  const Report other = run(TestPlugin::Fault::kThrowsOther);
  EXPECT_EQ(other.outcomeOf("parameters.configure_checks_values"), Outcome::kFail);
  EXPECT_NE(other.find("parameters.configure_checks_values")->message.find("bad count"),
            std::string::npos);
}

TEST(CheckParameters, RefusedExampleFails) {
  class BadExample final : public Plugin {
   public:
    ParamSchema parameters() const override { return testSchema(); }
    std::string exampleParameters() const override { return "{count: 9}"; }
    void configure(const YAML::Node&, const PluginContext&) override {}
  };
  Report report;
  const YAML::Node validated =
      checkParameters([] { return std::make_shared<BadExample>(); }, ParameterCheckOptions{}, report);
  EXPECT_FALSE(validated.IsDefined() && !validated.IsNull());
  EXPECT_EQ(report.outcomeOf("parameters.example"), Outcome::kFail);
  EXPECT_NE(report.find("parameters.example")->message.find("plugin.count"), std::string::npos);
}

}  // namespace
}  // namespace vilog::conformance
