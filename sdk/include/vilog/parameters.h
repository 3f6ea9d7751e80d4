#pragma once
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vilog/export.h"

namespace vilog {

/// The type of a declared parameter.
///   kBool, kInt, kDouble, kString  scalars (a kDouble accepts an integer literal too).
///   kVector   a sequence of numbers, of a fixed length when size() >= 0.
///   kStringList a sequence of strings.
///   kMap      a map with declared children (unknown keys are errors).
///   kDict     a map with free keys, each value validated by one value spec (e.g. per-sensor).
///   kList     a sequence, each item validated by one item spec.
///   kAny      accepted as it is; the plugin validates it in configure().
enum class ParamType { kBool, kInt, kDouble, kString, kVector, kStringList, kMap, kDict, kList, kAny };

/// Human-readable name of a type ("a number", "a map", ...), as error messages use it.
VILOG_API std::string describe(ParamType type);

/// One declared parameter: name, type, default, range, choices and a line of documentation.
/// A plugin declares its parameters once (Plugin::parameters()); validation of the config and
/// `vilog plugins --params` both come from that declaration. Built fluently:
///
///   ParamSpec::real("confidence", "chi-square confidence level").withDefault("0.99")
///       .range(0.5, 0.999999)
///
/// A parameter is optional with a default, optional without one (absent from the validated
/// node), or required(). Defaults are YAML text, so any type can have one.
class VILOG_API ParamSpec {
 public:
  static ParamSpec boolean(std::string name, std::string doc);
  static ParamSpec integer(std::string name, std::string doc);
  static ParamSpec real(std::string name, std::string doc);
  static ParamSpec string(std::string name, std::string doc);
  /// A sequence of numbers; `size` < 0 for any length.
  static ParamSpec vector(std::string name, int size, std::string doc);
  static ParamSpec stringList(std::string name, std::string doc);
  static ParamSpec map(std::string name, std::string doc, std::vector<ParamSpec> children);
  static ParamSpec dict(std::string name, std::string doc, ParamSpec value);
  static ParamSpec list(std::string name, std::string doc, ParamSpec item);
  static ParamSpec any(std::string name, std::string doc);

  /// The value used when the key is absent, as YAML text ("0.99", "[0, 0, 1]", "{}").
  ParamSpec& withDefault(std::string yaml);
  /// The key must be present.
  ParamSpec& required();
  /// Inclusive numeric bounds (for kInt, kDouble, and each entry of a kVector).
  ParamSpec& range(double lo, double hi);
  /// Exclusive lower bound (e.g. a standard deviation > 0).
  ParamSpec& greaterThan(double lo);
  /// The allowed values of a kString.
  ParamSpec& oneOf(std::vector<std::string> choices);
  /// The value may be YAML null (`~`), kept as null (e.g. "no origin yet").
  ParamSpec& nullable();
  /// The unit shown by `--params` ("m", "s", "deg", "rad/s/sqrt(Hz)").
  ParamSpec& unit(std::string unit);

  const std::string& name() const { return name_; }
  const std::string& doc() const { return doc_; }
  ParamType type() const { return type_; }
  int size() const { return size_; }
  bool isRequired() const { return required_; }
  bool isNullable() const { return nullable_; }
  const std::optional<std::string>& defaultYaml() const { return default_yaml_; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  bool loExclusive() const { return lo_exclusive_; }
  const std::vector<std::string>& choices() const { return choices_; }
  const std::string& unitName() const { return unit_; }
  /// Children of a kMap; the value spec of a kDict or the item spec of a kList (one entry).
  const std::vector<ParamSpec>& children() const { return children_; }

 private:
  ParamSpec(std::string name, ParamType type, std::string doc);

  std::string name_;
  ParamType type_;
  std::string doc_;
  int size_ = -1;
  bool required_ = false;
  bool nullable_ = false;
  std::optional<std::string> default_yaml_;
  double lo_ = -std::numeric_limits<double>::infinity();
  double hi_ = std::numeric_limits<double>::infinity();
  bool lo_exclusive_ = false;
  std::vector<std::string> choices_;
  std::string unit_;
  std::vector<ParamSpec> children_;
};

/// The declared parameters of a plugin: the children of its config node.
using ParamSchema = std::vector<ParamSpec>;

/// Checks `node` (a map, or null for "all defaults") against `schema` at every depth and returns
/// a fresh copy with every default filled in. `path` is the dotted key path of `node` in the
/// config ("sensors.imu0"), used in messages. Throws ConfigError naming the full key path of the
/// first problem and what was expected: an unknown key (with the closest declared name, if
/// any), a missing required key, a wrong type, a value out of range or not among the choices,
/// a vector of the wrong length, a NaN. Duplicate keys are the config loader's to find.
VILOG_API YAML::Node validateParameters(const YAML::Node& node, const ParamSchema& schema,
                                        const std::string& path);

/// The shortest decimal text that reads back as `value` ("0.5", "1e-06"), integers in full
/// ("1000", not "1e+03"); "nan", "inf", "-inf". Messages and `--params` use it.
VILOG_API std::string formatParamNumber(double value);

/// A spec's numeric bounds as text ("[0, 1]", "(0, 10]", "> 0", "<= 5"); empty when unbounded.
VILOG_API std::string describeBounds(const ParamSpec& spec);

/// A human-readable table of a schema (name, type, default, range, unit, doc), nested keys
/// indented, as `vilog plugins --params NAME` prints it.
VILOG_API std::string formatParameters(const ParamSchema& schema);

}  // namespace vilog
