// validateParameters: every ParamSpec type, defaults filled at every depth, each kind of error
// with its full key path and message, and that the input is never changed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "vilog/errors.h"
#include "vilog/parameters.h"

namespace vilog {
namespace {

using ::testing::HasSubstr;

// Runs `body`, which must throw ConfigError; returns it (fails the test otherwise).
ConfigError expectConfigError(const std::function<void()>& body) {
  try {
    body();
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return ConfigError("", "");
}

// An IMU-like schema three levels deep: sensors.imu0.noise.gyro_sigma.
ParamSchema noiseSchema() {
  return {
      ParamSpec::map(
          "noise", "white noise and random walks",
          {
              ParamSpec::real("gyro_sigma", "gyro white noise").greaterThan(0).required(),
              ParamSpec::real("accel_sigma", "accel white noise")
                  .greaterThan(0)
                  .withDefault("0.02"),
              ParamSpec::map(
                  "walk", "random walks",
                  {
                      ParamSpec::real("gyro", "gyro bias walk").range(0, 1).withDefault("1e-5"),
                  }),
          }),
  };
}

// One parameter of each type, all with defaults.
ParamSchema everyTypeSchema() {
  return {
      ParamSpec::boolean("flag", "a flag").withDefault("true"),
      ParamSpec::integer("count", "a count").range(0, 10).withDefault("3"),
      ParamSpec::real("scale", "a scale").range(0.5, 1).withDefault("0.99"),
      ParamSpec::string("mode", "a mode").oneOf({"fast", "slow"}).withDefault("fast"),
      ParamSpec::vector("lever_arm", 3, "a lever arm").withDefault("[0, -0.07, -0.365]").unit("m"),
      ParamSpec::stringList("topics", "topics").withDefault("[/a, /b]"),
      ParamSpec::map("inner", "a nested map",
                     {ParamSpec::map("deeper", "depth 2",
                                     {ParamSpec::integer("leaf", "depth 3").withDefault("7")})}),
      ParamSpec::dict("per_sensor", "free keys", ParamSpec::real("value", "each").range(0, 1))
          .withDefault("{a: 0.5}"),
      ParamSpec::list("items", "items",
                      ParamSpec::map("item", "one item",
                                     {ParamSpec::string("name", "its name").required(),
                                      ParamSpec::real("weight", "its weight").withDefault("1")}))
          .withDefault("[{name: x}]"),
      ParamSpec::any("extra", "anything").withDefault("{free: [1, {two: 2}]}"),
      ParamSpec::real("no_default", "optional without a default"),
  };
}

TEST(ParamSpecTest, BuildersSetEveryField) {
  const ParamSpec spec = ParamSpec::real("sigma", "a sigma")
                             .range(0, 5)
                             .greaterThan(0)
                             .withDefault("0.1")
                             .unit("m")
                             .nullable();
  EXPECT_EQ(spec.name(), "sigma");
  EXPECT_EQ(spec.doc(), "a sigma");
  EXPECT_EQ(spec.type(), ParamType::kDouble);
  EXPECT_EQ(spec.lo(), 0.0);
  EXPECT_EQ(spec.hi(), 5.0);
  EXPECT_TRUE(spec.loExclusive());
  ASSERT_TRUE(spec.defaultYaml().has_value());
  EXPECT_EQ(*spec.defaultYaml(), "0.1");
  EXPECT_EQ(spec.unitName(), "m");
  EXPECT_TRUE(spec.isNullable());
  EXPECT_FALSE(spec.isRequired());

  // range() after greaterThan() makes the lower bound inclusive again.
  EXPECT_FALSE(ParamSpec::real("x", "").greaterThan(0).range(0, 1).loExclusive());

  const ParamSpec vec = ParamSpec::vector("v", 3, "");
  EXPECT_EQ(vec.type(), ParamType::kVector);
  EXPECT_EQ(vec.size(), 3);
  EXPECT_EQ(ParamSpec::vector("w", -5, "").size(), -1);

  const ParamSpec dict = ParamSpec::dict("d", "", ParamSpec::integer("v", ""));
  ASSERT_EQ(dict.children().size(), 1u);
  EXPECT_EQ(dict.children()[0].type(), ParamType::kInt);
  const ParamSpec list = ParamSpec::list("l", "", ParamSpec::string("s", ""));
  ASSERT_EQ(list.children().size(), 1u);
  EXPECT_EQ(list.children()[0].type(), ParamType::kString);
  const ParamSpec map =
      ParamSpec::map("m", "", {ParamSpec::boolean("a", ""), ParamSpec::any("b", "")});
  ASSERT_EQ(map.children().size(), 2u);
  EXPECT_EQ(map.children()[1].type(), ParamType::kAny);
  EXPECT_EQ(ParamSpec::stringList("s", "").type(), ParamType::kStringList);
  EXPECT_TRUE(ParamSpec::string("s", "").required().isRequired());
  EXPECT_EQ(ParamSpec::string("s", "").oneOf({"a", "b"}).choices().size(), 2u);

  EXPECT_THROW(ParamSpec::real("x", "").range(2, 1), std::invalid_argument);
  EXPECT_THROW(ParamSpec::real("x", "").range(0, 1).greaterThan(1), std::invalid_argument);
}

TEST(ParamSpecTest, DescribeNamesEachType) {
  EXPECT_EQ(describe(ParamType::kDouble), "a number");
  EXPECT_EQ(describe(ParamType::kInt), "an integer");
  EXPECT_EQ(describe(ParamType::kMap), "a map");
  EXPECT_EQ(describe(ParamType::kVector), "a sequence of numbers");
  EXPECT_EQ(describe(ParamType::kStringList), "a sequence of strings");
  EXPECT_EQ(describe(ParamType::kList), "a sequence");
  EXPECT_EQ(describe(ParamType::kString), "a string");
  EXPECT_EQ(describe(ParamType::kAny), "any value");
  EXPECT_NE(describe(ParamType::kBool).find("true or false"), std::string::npos);
}

TEST(ValidateParametersTest, FillsEveryDefaultFromNull) {
  const YAML::Node out = validateParameters(YAML::Node(), everyTypeSchema(), "p");
  ASSERT_TRUE(out.IsMap());
  EXPECT_TRUE(out["flag"].as<bool>());
  EXPECT_EQ(out["count"].as<int>(), 3);
  EXPECT_DOUBLE_EQ(out["scale"].as<double>(), 0.99);
  EXPECT_EQ(out["mode"].as<std::string>(), "fast");
  ASSERT_EQ(out["lever_arm"].size(), 3u);
  EXPECT_DOUBLE_EQ(out["lever_arm"][2].as<double>(), -0.365);
  ASSERT_EQ(out["topics"].size(), 2u);
  EXPECT_EQ(out["topics"][1].as<std::string>(), "/b");
  EXPECT_EQ(out["inner"]["deeper"]["leaf"].as<int>(), 7);  // a map without a default: {}
  EXPECT_DOUBLE_EQ(out["per_sensor"]["a"].as<double>(), 0.5);
  ASSERT_EQ(out["items"].size(), 1u);
  EXPECT_EQ(out["items"][0]["name"].as<std::string>(), "x");
  EXPECT_DOUBLE_EQ(out["items"][0]["weight"].as<double>(), 1.0);  // item's own default
  EXPECT_EQ(out["extra"]["free"][1]["two"].as<int>(), 2);
  EXPECT_FALSE(out["no_default"].IsDefined());  // optional without default stays absent
  // Declaration order.
  std::vector<std::string> keys;
  for (const auto& entry : out) keys.push_back(entry.first.as<std::string>());
  EXPECT_EQ(keys, (std::vector<std::string>{"flag", "count", "scale", "mode", "lever_arm", "topics",
                                            "inner", "per_sensor", "items", "extra"}));
}

TEST(ValidateParametersTest, KeepsWrittenValuesAndFillsTheRestAtDepthThree) {
  const YAML::Node in = YAML::Load("noise: {gyro_sigma: 0.003, walk: {}}");
  const YAML::Node out = validateParameters(in, noiseSchema(), "sensors.imu0");
  EXPECT_DOUBLE_EQ(out["noise"]["gyro_sigma"].as<double>(), 0.003);
  EXPECT_DOUBLE_EQ(out["noise"]["accel_sigma"].as<double>(), 0.02);
  EXPECT_DOUBLE_EQ(out["noise"]["walk"]["gyro"].as<double>(), 1e-5);
  // A null map (`walk:` with nothing under it) means all defaults too.
  const YAML::Node out2 =
      validateParameters(YAML::Load("noise: {gyro_sigma: 1, walk: }"), noiseSchema(), "s");
  EXPECT_DOUBLE_EQ(out2["noise"]["walk"]["gyro"].as<double>(), 1e-5);
}

TEST(ValidateParametersTest, NeverChangesItsInputAndReturnsADeepCopy) {
  const std::string text = "noise:\n  gyro_sigma: 0.5\n";
  YAML::Node in = YAML::Load(text);
  YAML::Node out = validateParameters(in, noiseSchema(), "s");
  // No key was inserted into the input by lookups of absent keys.
  EXPECT_EQ(in["noise"].size(), 1u);
  EXPECT_EQ(YAML::Dump(in), YAML::Dump(YAML::Load(text)));
  // The output is not sharing nodes with the input.
  out["noise"]["gyro_sigma"] = 9;
  EXPECT_EQ(in["noise"]["gyro_sigma"].as<std::string>(), "0.5");

  YAML::Node any_in = YAML::Load("extra: {a: [1, 2]}");
  YAML::Node any_out = validateParameters(any_in, everyTypeSchema(), "p");
  any_out["extra"]["a"][0] = 5;
  EXPECT_EQ(any_in["extra"]["a"][0].as<int>(), 1);
}

TEST(ValidateParametersTest, MissingRequiredKeyAtDepthThree) {
  const ParamSchema schema = {
      ParamSpec::map("a", "", {ParamSpec::map("b", "", {ParamSpec::integer("c", "").required()})})};
  const ConfigError error =
      expectConfigError([&] { validateParameters(YAML::Load("a: {b: {}}"), schema, "root"); });
  EXPECT_EQ(error.keyPath(), "root.a.b.c");
  EXPECT_THAT(error.expected(), HasSubstr("missing required key"));
  EXPECT_THAT(error.expected(), HasSubstr("an integer"));
  EXPECT_EQ(std::string(error.what()), "key 'root.a.b.c': " + error.expected());
  EXPECT_TRUE(error.location().empty());
  // Absent parents are validated as {}: the missing leaf is reported the same way.
  const ConfigError from_null =
      expectConfigError([&] { validateParameters(YAML::Node(), schema, "root"); });
  EXPECT_EQ(from_null.keyPath(), "root.a.b.c");
}

TEST(ValidateParametersTest, UnknownKeySuggestsTheClosestDeclaredOne) {
  const ConfigError error = expectConfigError([] {
    validateParameters(YAML::Load("noise: {gyro_sigma: 1, walk: {gyr: 1}}"), noiseSchema(),
                       "sensors.imu0");
  });
  EXPECT_EQ(error.keyPath(), "sensors.imu0.noise.walk.gyr");
  EXPECT_THAT(error.expected(), HasSubstr("unknown key"));
  EXPECT_THAT(error.expected(), HasSubstr("did you mean 'gyro'?"));

  const ConfigError transposed = expectConfigError(
      [] { validateParameters(YAML::Load("noise: {gyro_sgima: 1}"), noiseSchema(), "s"); });
  EXPECT_EQ(transposed.keyPath(), "s.noise.gyro_sgima");
  EXPECT_THAT(transposed.expected(), HasSubstr("did you mean 'gyro_sigma'?"));

  const ConfigError far = expectConfigError([] {
    validateParameters(YAML::Load("noise: {gyro_sigma: 1, temperature: 3}"), noiseSchema(), "s");
  });
  EXPECT_EQ(far.keyPath(), "s.noise.temperature");
  EXPECT_EQ(far.expected().find("did you mean"), std::string::npos);
  EXPECT_THAT(far.expected(), HasSubstr("known keys: gyro_sigma, accel_sigma, walk"));

  // At the top level, with an empty path.
  const ConfigError top =
      expectConfigError([] { validateParameters(YAML::Load("noize: {}"), noiseSchema(), ""); });
  EXPECT_EQ(top.keyPath(), "noize");
  EXPECT_THAT(top.expected(), HasSubstr("did you mean 'noise'?"));
}

TEST(ValidateParametersTest, WrongTypeForANumberQuotesTheValue) {
  const ParamSchema schema = {ParamSpec::real("confidence", "").range(0.5, 1)};
  const ConfigError error = expectConfigError(
      [&] { validateParameters(YAML::Load("confidence: abc"), schema, "policy"); });
  EXPECT_EQ(error.keyPath(), "policy.confidence");
  EXPECT_EQ(error.expected(), "expected a number in [0.5, 1], got 'abc'");
  EXPECT_EQ(std::string(error.what()),
            "key 'policy.confidence': expected a number in [0.5, 1], got 'abc'");
  // A quoted number is a string.
  const ConfigError quoted = expectConfigError(
      [&] { validateParameters(YAML::Load("confidence: '0.9'"), schema, "policy"); });
  EXPECT_THAT(quoted.expected(), HasSubstr("got '0.9' (quoted, so a string)"));
  // Containers.
  const ConfigError map = expectConfigError(
      [&] { validateParameters(YAML::Load("confidence: {a: 1}"), schema, "policy"); });
  EXPECT_EQ(map.expected(), "expected a number in [0.5, 1], got a map");
  // An integer literal is a fine number.
  EXPECT_DOUBLE_EQ(
      validateParameters(YAML::Load("confidence: 1"), schema, "p")["confidence"].as<double>(), 1.0);
}

TEST(ValidateParametersTest, MapWhereASequenceIsExpected) {
  const ParamSchema schema = {ParamSpec::vector("lever_arm", 3, "")};
  const ConfigError error = expectConfigError([&] {
    validateParameters(YAML::Load("lever_arm: {x: 0, y: 0, z: 1}"), schema, "sensors.gnss0");
  });
  EXPECT_EQ(error.keyPath(), "sensors.gnss0.lever_arm");
  EXPECT_EQ(error.expected(), "expected a sequence of 3 numbers, got a map");

  const ParamSchema list_schema = {ParamSpec::list("items", "", ParamSpec::integer("i", ""))};
  EXPECT_EQ(expectConfigError([&] {
              validateParameters(YAML::Load("items: 3"), list_schema, "p");
            }).expected(),
            "expected a sequence, got 3");
  const ParamSchema strings = {ParamSpec::stringList("topics", "")};
  const ConfigError item = expectConfigError(
      [&] { validateParameters(YAML::Load("topics: [/a, {b: 1}]"), strings, "p"); });
  EXPECT_EQ(item.keyPath(), "p.topics[1]");
  EXPECT_EQ(item.expected(), "expected a string, got a map");
}

TEST(ValidateParametersTest, IntegersAreStrict) {
  const ParamSchema schema = {ParamSpec::integer("window", "").range(2, 1000)};
  const auto check = [&](const std::string& value) {
    return expectConfigError(
        [&] { validateParameters(YAML::Load("window: " + value), schema, "estimator"); });
  };
  EXPECT_EQ(check("1.5").expected(), "expected an integer in [2, 1000], got 1.5");
  EXPECT_EQ(check("20.0").expected(), "expected an integer in [2, 1000], got 20.0");
  EXPECT_EQ(check("1e3").expected(), "expected an integer in [2, 1000], got 1e3");
  EXPECT_EQ(check("abc").expected(), "expected an integer in [2, 1000], got 'abc'");
  EXPECT_EQ(check("1001").expected(), "expected an integer in [2, 1000], got 1001");
  EXPECT_EQ(check("1").keyPath(), "estimator.window");
  EXPECT_THAT(check("99999999999999999999").expected(), HasSubstr("64-bit"));
  EXPECT_EQ(validateParameters(YAML::Load("window: 1000"), schema, "e")["window"].as<int>(), 1000);
  EXPECT_EQ(validateParameters(YAML::Load("window: +2"), schema, "e")["window"].as<int>(), 2);
}

TEST(ValidateParametersTest, BooleansAreOnlyTrueOrFalse) {
  const ParamSchema schema = {ParamSpec::boolean("estimate", "")};
  for (const std::string bad : {"yes", "on", "1", "True", "'true'"}) {
    const ConfigError error = expectConfigError(
        [&] { validateParameters(YAML::Load("estimate: " + bad), schema, "sensors.cam0.dt"); });
    EXPECT_EQ(error.keyPath(), "sensors.cam0.dt.estimate") << bad;
    EXPECT_THAT(error.expected(), HasSubstr("expected true or false, got")) << bad;
  }
  EXPECT_FALSE(
      validateParameters(YAML::Load("estimate: false"), schema, "p")["estimate"].as<bool>());
}

TEST(ValidateParametersTest, OutOfRangeNamesTheBounds) {
  const ParamSchema schema = {
      ParamSpec::real("sigma", "").greaterThan(0),
      ParamSpec::real("interval", "").range(0, 60).greaterThan(0),
      ParamSpec::real("ratio", "").range(0, 1),
      ParamSpec::real("at_least", "").range(1, std::numeric_limits<double>::infinity()),
      ParamSpec::integer("at_most", "").range(-std::numeric_limits<double>::infinity(), 5),
  };
  const auto check = [&](const std::string& text) {
    return expectConfigError([&] { validateParameters(YAML::Load(text), schema, "p"); });
  };
  EXPECT_EQ(check("sigma: -1").expected(), "expected a number > 0, got -1");
  EXPECT_EQ(check("sigma: 0").expected(), "expected a number > 0, got 0");  // exclusive
  EXPECT_EQ(check("interval: 0").expected(), "expected a number in (0, 60], got 0");
  EXPECT_EQ(check("interval: 60.5").expected(), "expected a number in (0, 60], got 60.5");
  EXPECT_EQ(check("ratio: 1.0001").expected(), "expected a number in [0, 1], got 1.0001");
  EXPECT_EQ(check("at_least: 0.5").expected(), "expected a number >= 1, got 0.5");
  EXPECT_EQ(check("at_most: 6").expected(), "expected an integer <= 5, got 6");
  // Inclusive bounds accept their ends.
  const YAML::Node ok =
      validateParameters(YAML::Load("interval: 60\nratio: 0\nsigma: 1e-9"), schema, "p");
  EXPECT_DOUBLE_EQ(ok["interval"].as<double>(), 60.0);
  EXPECT_DOUBLE_EQ(ok["ratio"].as<double>(), 0.0);
}

TEST(ValidateParametersTest, NanAndInfinityAreRefused) {
  const ParamSchema schema = {ParamSpec::real("x", ""), ParamSpec::vector("v", -1, ""),
                              ParamSpec::integer("n", "")};
  for (const std::string bad : {".nan", ".NaN", ".inf", "-.inf", "+.Inf", "nan", "1e400"}) {
    const ConfigError error =
        expectConfigError([&] { validateParameters(YAML::Load("x: " + bad), schema, "a.b"); });
    EXPECT_EQ(error.keyPath(), "a.b.x") << bad;
    EXPECT_THAT(error.expected(), HasSubstr("NaN and infinity are not allowed")) << bad;
  }
  const ConfigError in_vector =
      expectConfigError([&] { validateParameters(YAML::Load("v: [1, .nan]"), schema, "a.b"); });
  EXPECT_EQ(in_vector.keyPath(), "a.b.v[1]");
  EXPECT_THAT(in_vector.expected(), HasSubstr("NaN"));
  EXPECT_THAT(
      expectConfigError([&] { validateParameters(YAML::Load("n: .inf"), schema, "p"); }).expected(),
      HasSubstr("not allowed"));
}

TEST(ValidateParametersTest, ChoicesAreChecked) {
  const ParamSchema schema = {ParamSpec::string("origin", "").oneOf({"first_fix", "config"})};
  const ConfigError error = expectConfigError(
      [&] { validateParameters(YAML::Load("origin: fist_fix"), schema, "sensors.gnss0"); });
  EXPECT_EQ(error.keyPath(), "sensors.gnss0.origin");
  EXPECT_EQ(error.expected(), "expected one of 'first_fix', 'config', got 'fist_fix'");
  EXPECT_EQ(
      validateParameters(YAML::Load("origin: config"), schema, "p")["origin"].as<std::string>(),
      "config");
}

TEST(ValidateParametersTest, VectorLengthAndEntries) {
  const ParamSchema schema = {ParamSpec::vector("lm_iterations", 2, "").range(0, 100)};
  const auto check = [&](const std::string& text) {
    return expectConfigError([&] { validateParameters(YAML::Load(text), schema, "estimator"); });
  };
  EXPECT_EQ(check("lm_iterations: [1, 2, 3]").expected(),
            "expected a sequence of 2 numbers, each in [0, 100], got a sequence of 3");
  EXPECT_EQ(check("lm_iterations: []").expected(),
            "expected a sequence of 2 numbers, each in [0, 100], got an empty sequence");
  const ConfigError entry = check("lm_iterations: [4, 101]");
  EXPECT_EQ(entry.keyPath(), "estimator.lm_iterations[1]");
  EXPECT_EQ(entry.expected(), "expected a number in [0, 100], got 101");
  const ConfigError word = check("lm_iterations: [x, 1]");
  EXPECT_EQ(word.keyPath(), "estimator.lm_iterations[0]");
  EXPECT_EQ(word.expected(), "expected a number in [0, 100], got 'x'");
  // Any length when size < 0.
  const ParamSchema free = {ParamSpec::vector("v", -1, "")};
  EXPECT_EQ(validateParameters(YAML::Load("v: [1, 2, 3, 4]"), free, "p")["v"].size(), 4u);
}

TEST(ValidateParametersTest, NullOnlyWhereNullable) {
  const ParamSchema schema = {
      ParamSpec::real("maybe", "").nullable().withDefault("1"),
      ParamSpec::real("never", "").withDefault("1"),
      ParamSpec::map("origin", "", {ParamSpec::real("lat_deg", "").required()}).nullable(),
  };
  const YAML::Node out = validateParameters(YAML::Load("maybe: ~\norigin: null"), schema, "p");
  EXPECT_TRUE(out["maybe"].IsNull());
  EXPECT_TRUE(out["origin"].IsNull());
  EXPECT_DOUBLE_EQ(out["never"].as<double>(), 1.0);
  // A nullable map that is absent stays absent (its required child is not asked for).
  EXPECT_FALSE(validateParameters(YAML::Node(), schema, "p")["origin"].IsDefined());
  const ConfigError error = expectConfigError(
      [&] { validateParameters(YAML::Load("never: ~"), schema, "sensors.gnss0"); });
  EXPECT_EQ(error.keyPath(), "sensors.gnss0.never");
  EXPECT_EQ(error.expected(), "expected a number, got null");
  // The nullable type says so in its message.
  EXPECT_EQ(expectConfigError([&] {
              validateParameters(YAML::Load("maybe: x"), schema, "p");
            }).expected(),
            "expected a number or null, got 'x'");
}

TEST(ValidateParametersTest, DictValuesAndListItemsCarryTheirPath) {
  const ParamSchema schema = everyTypeSchema();
  const ConfigError dict = expectConfigError(
      [&] { validateParameters(YAML::Load("per_sensor: {cam0: 0.5, cam1: 2}"), schema, "s"); });
  EXPECT_EQ(dict.keyPath(), "s.per_sensor.cam1");
  EXPECT_EQ(dict.expected(), "expected a number in [0, 1], got 2");

  const ConfigError item = expectConfigError([&] {
    validateParameters(YAML::Load("items: [{name: a}, {name: b, wieght: 2}]"), schema, "s");
  });
  EXPECT_EQ(item.keyPath(), "s.items[1].wieght");
  EXPECT_THAT(item.expected(), HasSubstr("did you mean 'weight'?"));

  const ConfigError missing = expectConfigError(
      [&] { validateParameters(YAML::Load("items: [{weight: 2}]"), schema, "s"); });
  EXPECT_EQ(missing.keyPath(), "s.items[0].name");

  // Dict entries keep the file's order.
  const YAML::Node out =
      validateParameters(YAML::Load("per_sensor: {z: 0.1, a: 0.2}"), schema, "s");
  std::vector<std::string> keys;
  for (const auto& entry : out["per_sensor"]) keys.push_back(entry.first.as<std::string>());
  EXPECT_EQ(keys, (std::vector<std::string>{"z", "a"}));
}

TEST(ValidateParametersTest, NodeMustBeAMap) {
  const ConfigError error = expectConfigError(
      [] { validateParameters(YAML::Load("[1, 2]"), noiseSchema(), "sensors.imu0"); });
  EXPECT_EQ(error.keyPath(), "sensors.imu0");
  EXPECT_EQ(error.expected(), "expected a map, got a sequence of 2");
  const ConfigError inner =
      expectConfigError([] { validateParameters(YAML::Load("noise: 3"), noiseSchema(), "s"); });
  EXPECT_EQ(inner.keyPath(), "s.noise");
  EXPECT_EQ(inner.expected(), "expected a map, got 3");
}

TEST(ValidateParametersTest, InvalidDeclaredDefaultIsReported) {
  const ParamSchema bad_value = {ParamSpec::real("x", "").range(0, 1).withDefault("5")};
  const ConfigError error =
      expectConfigError([&] { validateParameters(YAML::Node(), bad_value, "p"); });
  EXPECT_EQ(error.keyPath(), "p.x");
  EXPECT_THAT(error.expected(), HasSubstr("declared default"));
  const ParamSchema bad_yaml = {ParamSpec::vector("v", 2, "").withDefault("[1, 2")};
  EXPECT_THAT(
      expectConfigError([&] { validateParameters(YAML::Node(), bad_yaml, "p"); }).expected(),
      HasSubstr("not valid YAML"));
}

TEST(ValidateParametersTest, StringsAcceptAnyScalarAndAnyAcceptsAnything) {
  const ParamSchema schema = {ParamSpec::string("topic", ""), ParamSpec::any("blob", "")};
  const YAML::Node out = validateParameters(YAML::Load("topic: 123\nblob: ~"), schema, "p");
  EXPECT_EQ(out["topic"].as<std::string>(), "123");
  EXPECT_TRUE(out["blob"].IsNull());
  EXPECT_EQ(expectConfigError([&] {
              validateParameters(YAML::Load("topic: [a]"), schema, "p");
            }).expected(),
            "expected a string, got a sequence of 1");
}

}  // namespace
}  // namespace vilog
