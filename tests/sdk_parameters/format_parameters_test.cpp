// formatParameters: the `vilog plugins --params` table, checked line by line.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "vilog/parameters.h"

namespace vilog {
namespace {

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(FormatParametersTest, EmptySchema) { EXPECT_EQ(formatParameters({}), "(no parameters)\n"); }

TEST(FormatParametersTest, AlignedColumnsWithNestedKeysIndented) {
  const ParamSchema schema = {
      ParamSpec::real("confidence", "chi-square level").withDefault("0.99").range(0.5, 1),
      ParamSpec::map(
          "noise", "noise densities",
          {ParamSpec::real("gyro", "gyro white noise").greaterThan(0).required().unit("rad/s")}),
      ParamSpec::string("mode", "how").oneOf({"a", "b"}).withDefault("a"),
  };
  // Column widths: name 10 ("confidence"), type 6 ("double"), default 10 ("(required)"),
  // range 8 ("[0.5, 1]"), unit 5 ("rad/s"); two spaces between columns.
  const std::vector<std::string> expected = {
      "name        type    default     range     unit   doc",
      "confidence  double  0.99        [0.5, 1]         chi-square level",
      "noise       map     -                            noise densities",
      "  gyro      double  (required)  > 0       rad/s  gyro white noise",
      "mode        string  a           {a, b}           how",
  };
  EXPECT_EQ(lines(formatParameters(schema)), expected);
}

TEST(FormatParametersTest, DictListVectorAndNullableRows) {
  const ParamSchema schema = {
      ParamSpec::dict("per", "per sensor",
                      ParamSpec::map("v", "entry", {ParamSpec::integer("n", "count")})),
      ParamSpec::list("items", "items", ParamSpec::boolean("b", "flag")),
      ParamSpec::vector("arm", 3, "lever arm").withDefault("[0, 0,\n 1]").unit("m"),
      ParamSpec::real("opt", "optional").nullable(),
  };
  const std::vector<std::string> out = lines(formatParameters(schema));
  ASSERT_EQ(out.size(), 8u);
  EXPECT_EQ(out[1].substr(0, 12), "per       di");
  EXPECT_EQ(out[2].substr(0, 7), "  <key>");
  EXPECT_EQ(out[3].substr(0, 7), "    n  ");
  EXPECT_EQ(out[4].substr(0, 5), "items");
  EXPECT_EQ(out[5].substr(0, 8), "  [item]");
  EXPECT_NE(out[6].find("vector[3]"), std::string::npos) << out[6];
  EXPECT_NE(out[6].find("[0, 0,  1]"), std::string::npos) << out[6];  // newline flattened
  EXPECT_NE(out[6].find(" m "), std::string::npos) << out[6];
  EXPECT_NE(out[6].find("lever arm"), std::string::npos);
  EXPECT_NE(out[7].find("double|null"), std::string::npos) << out[7];
  EXPECT_NE(out[7].find(" - "), std::string::npos) << out[7];  // no default
}

}  // namespace
}  // namespace vilog
