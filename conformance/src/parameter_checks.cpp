// The parameter checks: the example parameters configure the plugin; auto-generated bad inputs
// are refused with a ConfigError naming their key.
#include "vilog/conformance/parameter_checks.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <utility>

#include "plugin_host/plugin_call.h"
#include "silent_logger.h"
#include "vilog/errors.h"

namespace vilog::conformance {
namespace {

constexpr const char* kUnknownKey = "conformance_unknown_key";

// One step of a path into a YAML tree: a map key or a sequence index.
struct Segment {
  bool is_index = false;
  std::string key;
  std::size_t index = 0;
};
using Segments = std::vector<Segment>;

Segments withKey(Segments at, const std::string& key) {
  at.push_back(Segment{false, key, 0});
  return at;
}

Segments withIndex(Segments at, std::size_t index) {
  at.push_back(Segment{true, std::string(), index});
  return at;
}

std::string joinKey(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// The value of `key` in `map` by const iteration (non-const operator[] would insert it).
YAML::Node findChild(const YAML::Node& map, const std::string& key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (YAML::const_iterator it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

// The node at `parent` inside `root`, creating empty maps for missing (or null) map keys.
// Returns an undefined node when an index does not exist. Nodes are rebound with reset(), never
// assigned (assignment would overwrite the tree).
YAML::Node navigate(YAML::Node root, const Segments& parent) {
  YAML::Node current;
  current.reset(root);
  for (const Segment& segment : parent) {
    if (segment.is_index) {
      if (!current.IsSequence() || segment.index >= current.size()) {
        return YAML::Node(YAML::NodeType::Undefined);
      }
      YAML::Node next = current[segment.index];
      current.reset(next);
    } else {
      if (!current.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
      YAML::Node existing = findChild(current, segment.key);
      if (!existing.IsDefined() || existing.IsNull()) {
        current[segment.key] = YAML::Node(YAML::NodeType::Map);
      }
      YAML::Node next = current[segment.key];
      current.reset(next);
    }
  }
  return current;
}

// Sets (or, with no value, removes) the last segment of `at` inside `root`.
void setAt(YAML::Node& root, const Segments& at, const std::optional<YAML::Node>& value) {
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  const Segments parent(at.begin(), at.end() - 1);
  YAML::Node node = navigate(root, parent);
  const Segment& last = at.back();
  if (last.is_index) {
    if (!node.IsSequence() || last.index >= node.size()) return;
    if (value) node[last.index] = YAML::Clone(*value);
    return;
  }
  if (!node.IsMap()) return;
  if (value) {
    node[last.key] = YAML::Clone(*value);
  } else {
    node.remove(last.key);
  }
}

std::string formatNumber(double value) { return formatParamNumber(value); }

std::string boundsText(const ParamSpec& spec) {
  const std::string bounds = describeBounds(spec);
  return bounds.empty() ? "any" : bounds;
}

// A value inside the declared range (for filling a vector whose first entry is then broken).
double valueInRange(const ParamSpec& spec) {
  const bool has_lo = std::isfinite(spec.lo());
  const bool has_hi = std::isfinite(spec.hi());
  const bool zero_ok = (!has_lo || (spec.loExclusive() ? 0.0 > spec.lo() : 0.0 >= spec.lo())) &&
                       (!has_hi || 0.0 <= spec.hi());
  if (zero_ok) return 0.0;
  if (has_lo && has_hi) return 0.5 * (spec.lo() + spec.hi());
  if (has_lo) return spec.lo() + 1.0;
  return spec.hi();
}

// The shortest decimal text of a value beyond `bound` by about `step` (negative: below it):
// "0.009999" rather than "0.009999000000000001".
std::string justOutside(double bound, double step) {
  const double target = bound + step;
  char buffer[64];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, target);
    const double v = std::strtod(buffer, nullptr);
    const bool outside = step < 0 ? v < bound : v > bound;
    if (outside && std::fabs(v - target) <= std::fabs(step) * 0.5) return formatNumber(v);
  }
  return formatNumber(target);
}

// Just outside the bounds: {text, value} below the lower and above the upper bound.
std::vector<std::string> outOfRangeTexts(const ParamSpec& spec, bool integer) {
  std::vector<std::string> texts;
  constexpr double kIntegerLimit = 9.0e15;  // exactly representable neighbours
  if (std::isfinite(spec.lo())) {
    const double lo = spec.lo();
    if (integer) {
      if (std::fabs(lo) < kIntegerLimit) {
        const double below = spec.loExclusive() ? std::floor(lo) : std::ceil(lo) - 1.0;
        texts.push_back(std::to_string(static_cast<long long>(below)));
      }
    } else {
      texts.push_back(spec.loExclusive() ? formatNumber(lo)
                                         : justOutside(lo, -std::max(std::fabs(lo) * 1e-6, 1e-6)));
    }
  }
  if (std::isfinite(spec.hi())) {
    const double hi = spec.hi();
    if (integer) {
      if (std::fabs(hi) < kIntegerLimit) {
        texts.push_back(std::to_string(static_cast<long long>(std::floor(hi) + 1.0)));
      }
    } else {
      texts.push_back(justOutside(hi, std::max(std::fabs(hi) * 1e-6, 1e-6)));
    }
  }
  return texts;
}

// Wrong-type values, as YAML text, for a parameter of `spec`'s type.
std::vector<std::string> wrongTypeTexts(const ParamSpec& spec) {
  switch (spec.type()) {
    case ParamType::kBool: return {"not_a_bool", "{conformance: 1}"};
    case ParamType::kInt: return {"not_a_number", "2.5", "{conformance: 1}"};
    case ParamType::kDouble: return {"not_a_number", "{conformance: 1}"};
    case ParamType::kString: return {"{conformance: 1}", "[a, b]"};
    case ParamType::kVector: return {"not_a_number", "{conformance: 1}"};
    case ParamType::kStringList: return {"not_a_list", "{conformance: 1}"};
    case ParamType::kMap:
    case ParamType::kDict: return {"not_a_map", "[1, 2]"};
    case ParamType::kList: return {"not_a_list", "{conformance: 1}"};
    case ParamType::kAny: return {};
  }
  return {};
}

class CaseBuilder {
 public:
  explicit CaseBuilder(std::vector<BadParameterCase>& out) : out_(out) {}

  void mapCases(const std::vector<ParamSpec>& children, const Segments& at,
                const std::string& path, const YAML::Node& current) {
    addSet("unknown_key", joinKey(path, kUnknownKey),
           "unknown key '" + joinKey(path, kUnknownKey) + "' added", withKey(at, kUnknownKey),
           YAML::Node(1), false);
    for (const ParamSpec& child : children) {
      const std::string child_path = joinKey(path, child.name());
      const Segments child_at = withKey(at, child.name());
      if (child.isRequired()) {
        BadParameterCase kase;
        kase.kind = "missing";
        kase.key_path = child_path;
        kase.description = "required key '" + child_path + "' removed";
        kase.apply = [child_at](YAML::Node& root) { setAt(root, child_at, std::nullopt); };
        out_.push_back(std::move(kase));
      }
      valueCases(child, child_at, child_path, findChild(current, child.name()));
    }
  }

  void valueCases(const ParamSpec& spec, const Segments& at, const std::string& path,
                  const YAML::Node& current) {
    for (const std::string& text : wrongTypeTexts(spec)) {
      addSet("wrong_type", path, "'" + path + "' = " + text + " (declared " + describe(spec.type()) + ")",
             at, YAML::Load(text), false);
    }
    switch (spec.type()) {
      case ParamType::kInt:
      case ParamType::kDouble:
        for (const std::string& text : outOfRangeTexts(spec, spec.type() == ParamType::kInt)) {
          addSet("out_of_range", path,
                 "'" + path + "' = " + text + " (declared " + boundsText(spec) + ")", at,
                 YAML::Load(text), true);
        }
        break;
      case ParamType::kString:
        if (!spec.choices().empty()) {
          addSet("not_a_choice", path, "'" + path + "' = conformance_not_a_choice", at,
                 YAML::Node("conformance_not_a_choice"), true);
        }
        break;
      case ParamType::kVector: vectorCases(spec, at, path, current); break;
      case ParamType::kMap: mapCases(spec.children(), at, path, current); break;
      case ParamType::kList:
        if (!spec.children().empty() && current.IsDefined() && current.IsSequence() &&
            current.size() > 0) {
          valueCases(spec.children()[0], withIndex(at, 0), path + "[0]", current[0]);
        }
        break;
      case ParamType::kDict:
        if (!spec.children().empty() && current.IsDefined() && current.IsMap() &&
            current.size() > 0 && current.begin()->first.IsScalar()) {
          const std::string key = current.begin()->first.Scalar();
          valueCases(spec.children()[0], withKey(at, key), joinKey(path, key),
                     current.begin()->second);
        }
        break;
      default: break;
    }
  }

 private:
  void vectorCases(const ParamSpec& spec, const Segments& at, const std::string& path,
                   const YAML::Node& current) {
    // The vector to break: the example's, else the default, else in-range values.
    YAML::Node base;
    if (current.IsDefined() && current.IsSequence() && current.size() > 0) {
      base = YAML::Clone(current);
    } else if (spec.defaultYaml()) {
      try {
        base = YAML::Load(*spec.defaultYaml());
      } catch (const YAML::Exception&) {
      }
    }
    if (!base.IsDefined() || !base.IsSequence() || base.size() == 0) {
      base = YAML::Node(YAML::NodeType::Sequence);
      const int size = spec.size() > 0 ? spec.size() : 1;
      for (int i = 0; i < size; ++i) base.push_back(valueInRange(spec));
    }
    if (spec.size() >= 0) {
      YAML::Node longer = YAML::Clone(base);
      longer.push_back(valueInRange(spec));
      addSet("wrong_type", path,
             "'" + path + "' with " + std::to_string(longer.size()) + " entries (declared " +
                 std::to_string(spec.size()) + ")",
             at, longer, false);
    }
    for (const std::string& text : outOfRangeTexts(spec, false)) {
      YAML::Node broken = YAML::Clone(base);
      broken[0] = YAML::Load(text);
      addSet("out_of_range", path + "[0]",
             "'" + path + "[0]' = " + text + " (declared " + boundsText(spec) + ")", at, broken,
             true);
    }
  }

  void addSet(const std::string& kind, const std::string& key_path, const std::string& description,
              const Segments& at, const YAML::Node& value, bool value_check) {
    BadParameterCase kase;
    kase.kind = kind;
    kase.key_path = key_path;
    kase.description = description;
    const YAML::Node copy = YAML::Clone(value);
    kase.apply = [at, copy](YAML::Node& root) { setAt(root, at, copy); };
    kase.value_check = value_check;
    out_.push_back(std::move(kase));
  }

  std::vector<BadParameterCase>& out_;
};

// Whether `actual` names `expected` or a key below it.
bool namesKey(const std::string& actual, const std::string& expected) {
  if (actual == expected) return true;
  if (actual.size() <= expected.size() || actual.compare(0, expected.size(), expected) != 0) {
    return false;
  }
  const char next = actual[expected.size()];
  return next == '.' || next == '[';
}

std::string pluginLabel(const ParameterCheckOptions& options) {
  return "plugin under test (" + options.config_path + ")";
}

// Runs one case; returns the problem, or nothing when it was refused as it should be.
std::optional<std::string> runCase(const PluginFactory& factory, const ParameterCheckOptions& options,
                                   const ParamSchema& schema, const YAML::Node& base,
                                   const BadParameterCase& kase, bool validate) {
  YAML::Node node = YAML::Clone(base);
  if (!node.IsDefined() || node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
  kase.apply(node);
  const std::string expected_path = joinKey(options.config_path, kase.key_path);
  try {
    const std::shared_ptr<Plugin> plugin = factory();
    const YAML::Node params = validate ? validateParameters(node, schema, options.config_path) : node;
    const PluginContext context = kitContext(options);
    kernel::callPlugin(pluginLabel(options), "configure()",
                       [&] { plugin->configure(params, context); });
  } catch (const ConfigError& e) {
    if (namesKey(e.keyPath(), expected_path)) return std::nullopt;
    return expected_path + ": " + kase.description + ": the ConfigError names '" + e.keyPath() + "', not '" +
           expected_path + "' (" + e.expected() + ")";
  } catch (const std::exception& e) {
    return expected_path + ": " + kase.description + ": threw something else than a ConfigError: " + e.what();
  }
  return expected_path + ": " + kase.description + ": accepted without a ConfigError";
}

void reportKind(const std::string& name, const std::string& what, std::size_t cases,
                const std::vector<std::string>& problems, const std::string& example_path,
                Report& report) {
  if (cases == 0) {
    report.skip(name, "the schema yields no case of " + what);
    return;
  }
  if (problems.empty()) {
    report.pass(name, std::to_string(cases) + " case(s) of " + what +
                          " refused, each with a ConfigError naming its key (e.g. " +
                          example_path + ")");
    return;
  }
  report.fail(name,
              std::to_string(problems.size()) + " of " + std::to_string(cases) + " case(s) of " +
                  what + " not refused with a ConfigError naming the key; first: " + problems[0],
              problems);
}

}  // namespace

PluginContext kitContext(const ParameterCheckOptions& options) {
  return PluginContext{options.instance, options.config_path, options.config_dir,
                       &SilentLogger::instance()};
}

std::vector<BadParameterCase> badParameterCases(const ParamSchema& schema, const YAML::Node& example) {
  std::vector<BadParameterCase> cases;
  CaseBuilder(cases).mapCases(schema, Segments{}, std::string(), example);
  return cases;
}

YAML::Node checkParameters(const PluginFactory& factory, const ParameterCheckOptions& options,
                           Report& report) {
  ParamSchema schema;
  std::string example_text;
  YAML::Node example;
  try {
    const std::shared_ptr<Plugin> plugin = factory();
    schema = kernel::callPlugin(pluginLabel(options), "parameters()", [&] { return plugin->parameters(); });
    example_text = kernel::callPlugin(pluginLabel(options), "exampleParameters()",
                                      [&] { return plugin->exampleParameters(); });
    example = YAML::Load(example_text);
  } catch (const YAML::Exception& e) {
    report.fail("parameters.declared", "exampleParameters() is not YAML ('" + example_text +
                                           "'): " + e.what());
    return YAML::Node();
  } catch (const std::exception& e) {
    report.fail("parameters.declared", e.what());
    return YAML::Node();
  }
  if (!example.IsDefined() || example.IsNull()) example = YAML::Node(YAML::NodeType::Map);
  if (!example.IsMap()) {
    report.fail("parameters.declared", "exampleParameters() is not a YAML map: '" + example_text + "'");
    return YAML::Node();
  }
  report.pass("parameters.declared", std::to_string(schema.size()) +
                                         " top-level parameter(s); example " + example_text);

  YAML::Node validated;
  try {
    validated = validateParameters(example, schema, options.config_path);
    const std::shared_ptr<Plugin> plugin = factory();
    const PluginContext context = kitContext(options);
    kernel::callPlugin(pluginLabel(options), "configure()",
                       [&] { plugin->configure(validated, context); });
  } catch (const ConfigError& e) {
    report.fail("parameters.example", "the example parameters " + example_text +
                                          " are refused: " + e.what());
    return YAML::Node();
  } catch (const std::exception& e) {
    report.fail("parameters.example", "configure() with the example parameters threw: " +
                                          std::string(e.what()));
    return YAML::Node();
  }
  report.pass("parameters.example", "validateParameters then configure() accept " + example_text);

  const std::vector<BadParameterCase> cases = badParameterCases(schema, example);
  const std::vector<std::pair<std::string, std::string>> kinds = {
      {"missing", "a missing required key"},
      {"unknown_key", "an unknown key"},
      {"wrong_type", "a value of the wrong type"},
      {"out_of_range", "a value just outside the declared range"},
      {"not_a_choice", "a string not among the declared choices"}};
  for (const auto& [kind, what] : kinds) {
    std::size_t count = 0;
    std::vector<std::string> problems;
    std::string example_path;
    for (const BadParameterCase& kase : cases) {
      if (kase.kind != kind) continue;
      if (count++ == 0) example_path = joinKey(options.config_path, kase.key_path);
      if (auto problem = runCase(factory, options, schema, example, kase, /*validate=*/true)) {
        problems.push_back(*problem);
      }
    }
    reportKind("parameters." + kind, what, count, problems, example_path, report);
  }

  if (options.configure_must_check_values) {
    std::size_t count = 0;
    std::vector<std::string> problems;
    std::string example_path;
    for (const BadParameterCase& kase : cases) {
      if (!kase.value_check) continue;
      if (count++ == 0) example_path = joinKey(options.config_path, kase.key_path);
      if (auto problem = runCase(factory, options, schema, validated, kase, /*validate=*/false)) {
        problems.push_back(*problem);
      }
    }
    reportKind("parameters.configure_checks_values",
               "an out-of-range or not-a-choice value handed to configure() directly "
               "(without validateParameters)",
               count, problems, example_path, report);
  }
  return validated;
}

}  // namespace vilog::conformance
