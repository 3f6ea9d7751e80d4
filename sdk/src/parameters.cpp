// Parameter declarations (ParamSpec builders), their validation against a config node and the
// `vilog plugins --params` table.
//
// Decisions this file makes where the header is silent:
//  - Scalars follow YAML 1.2's core schema, strictly: a bool is exactly `true` or `false`; an
//    integer is a plain decimal literal ([-+]?[0-9]+, no "1.0", no "1e3", within int64); a number
//    is a plain decimal literal with optional fraction and exponent. A quoted scalar ('1.5', "1.5")
//    or one tagged !!str is a string and never a number or a bool. `.nan`, `.inf`, `nan`, `inf`
//    and literals that overflow a double are recognised and refused for every numeric type.
//  - range(lo, hi) sets both bounds inclusive (and clears an exclusive lower bound);
//    greaterThan(lo) sets an exclusive lower bound and keeps the upper one, so
//    `.range(0, 60).greaterThan(0)` reads "(0, 60]".
//  - A null value is kept only for a nullable() parameter. Otherwise a null kMap or kDict means
//    "empty" (`keyframe:` with nothing under it: all defaults), any other null is a type error.
//  - An absent key: required() → error; with a default → the default, parsed and validated like
//    a written value; a kMap without a default → validated as `{}` (its children's defaults are
//    filled, its required children reported missing) unless it is nullable(), in which case it
//    stays absent like any other optional parameter; a kDict without a default → `{}`.
//  - The validated map lists its keys in declaration order (deterministic whatever the order in
//    the file); kDict entries keep the file's order; kAny values are deep copies of the input.
//  - The first problem found is reported: a wrong node type, then unknown keys in the file's
//    order, then the declared keys in declaration order, depth first.
#include "vilog/parameters.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include "vilog/errors.h"

namespace vilog {

// ---------------------------------------------------------------------------------------------
// ParamSpec builders.

ParamSpec::ParamSpec(std::string name, ParamType type, std::string doc)
    : name_(std::move(name)), type_(type), doc_(std::move(doc)) {}

ParamSpec ParamSpec::boolean(std::string name, std::string doc) {
  return ParamSpec(std::move(name), ParamType::kBool, std::move(doc));
}

ParamSpec ParamSpec::integer(std::string name, std::string doc) {
  return ParamSpec(std::move(name), ParamType::kInt, std::move(doc));
}

ParamSpec ParamSpec::real(std::string name, std::string doc) {
  return ParamSpec(std::move(name), ParamType::kDouble, std::move(doc));
}

ParamSpec ParamSpec::string(std::string name, std::string doc) {
  return ParamSpec(std::move(name), ParamType::kString, std::move(doc));
}

ParamSpec ParamSpec::vector(std::string name, int size, std::string doc) {
  ParamSpec spec(std::move(name), ParamType::kVector, std::move(doc));
  spec.size_ = size < 0 ? -1 : size;
  return spec;
}

ParamSpec ParamSpec::stringList(std::string name, std::string doc) {
  return ParamSpec(std::move(name), ParamType::kStringList, std::move(doc));
}

ParamSpec ParamSpec::map(std::string name, std::string doc, std::vector<ParamSpec> children) {
  ParamSpec spec(std::move(name), ParamType::kMap, std::move(doc));
  spec.children_ = std::move(children);
  return spec;
}

ParamSpec ParamSpec::dict(std::string name, std::string doc, ParamSpec value) {
  ParamSpec spec(std::move(name), ParamType::kDict, std::move(doc));
  spec.children_.push_back(std::move(value));
  return spec;
}

ParamSpec ParamSpec::list(std::string name, std::string doc, ParamSpec item) {
  ParamSpec spec(std::move(name), ParamType::kList, std::move(doc));
  spec.children_.push_back(std::move(item));
  return spec;
}

ParamSpec ParamSpec::any(std::string name, std::string doc) {
  return ParamSpec(std::move(name), ParamType::kAny, std::move(doc));
}

ParamSpec& ParamSpec::withDefault(std::string yaml) {
  default_yaml_ = std::move(yaml);
  return *this;
}

ParamSpec& ParamSpec::required() {
  required_ = true;
  return *this;
}

ParamSpec& ParamSpec::range(double lo, double hi) {
  if (std::isnan(lo) || std::isnan(hi) || lo > hi) {
    throw std::invalid_argument("ParamSpec '" + name_ + "': range needs lo <= hi");
  }
  lo_ = lo;
  hi_ = hi;
  lo_exclusive_ = false;
  return *this;
}

ParamSpec& ParamSpec::greaterThan(double lo) {
  if (std::isnan(lo) || lo >= hi_) {
    throw std::invalid_argument("ParamSpec '" + name_ + "': greaterThan needs a bound below hi");
  }
  lo_ = lo;
  lo_exclusive_ = true;
  return *this;
}

ParamSpec& ParamSpec::oneOf(std::vector<std::string> choices) {
  choices_ = std::move(choices);
  return *this;
}

ParamSpec& ParamSpec::nullable() {
  nullable_ = true;
  return *this;
}

ParamSpec& ParamSpec::unit(std::string unit) {
  unit_ = std::move(unit);
  return *this;
}

std::string describe(ParamType type) {
  switch (type) {
    case ParamType::kBool:
      return "a boolean (true or false)";
    case ParamType::kInt:
      return "an integer";
    case ParamType::kDouble:
      return "a number";
    case ParamType::kString:
      return "a string";
    case ParamType::kVector:
      return "a sequence of numbers";
    case ParamType::kStringList:
      return "a sequence of strings";
    case ParamType::kMap:
      return "a map";
    case ParamType::kDict:
      return "a map";
    case ParamType::kList:
      return "a sequence";
    case ParamType::kAny:
      return "any value";
  }
  return "a value";
}

namespace {

// ---------------------------------------------------------------------------------------------
// Scalars.

enum class NumberKind { kNotNumber, kInteger, kReal, kNonFinite };

struct ParsedNumber {
  NumberKind kind = NumberKind::kNotNumber;
  double value = 0.0;
  bool integer_overflow = false;  // a kInteger literal outside int64
};

std::string toLower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// Parses a YAML 1.2 core-schema number literal. Locale independent.
ParsedNumber parseNumber(const std::string& text) {
  ParsedNumber result;
  if (text.empty()) return result;
  std::size_t start = (text[0] == '+' || text[0] == '-') ? 1 : 0;
  const std::string unsigned_lower = toLower(text.substr(start));
  if (unsigned_lower == ".inf" || unsigned_lower == "inf" || unsigned_lower == "infinity" ||
      unsigned_lower == ".nan" || unsigned_lower == "nan") {
    result.kind = NumberKind::kNonFinite;
    result.value = unsigned_lower.find("nan") != std::string::npos
                       ? std::nan("")
                       : (text[0] == '-' ? -HUGE_VAL : HUGE_VAL);
    return result;
  }
  std::size_t i = start;
  std::size_t int_digits = 0;
  std::size_t frac_digits = 0;
  bool has_point = false;
  bool has_exponent = false;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
    ++i;
    ++int_digits;
  }
  if (i < text.size() && text[i] == '.') {
    has_point = true;
    ++i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      ++i;
      ++frac_digits;
    }
  }
  if (int_digits + frac_digits == 0) return result;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    has_exponent = true;
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      ++i;
      ++exp_digits;
    }
    if (exp_digits == 0) return result;
  }
  if (i != text.size()) return result;

  // from_chars refuses a leading '+'.
  const std::size_t parse_from = text[0] == '+' ? 1 : 0;
  const char* first = text.data() + parse_from;
  const char* last = text.data() + text.size();
  double value = 0.0;
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) {
    value = std::strtod(text.c_str(), nullptr);  // ±HUGE_VAL on overflow, ~0 on underflow
  } else if (ec != std::errc() || ptr != last) {
    return result;
  }
  if (!std::isfinite(value)) {
    result.kind = NumberKind::kNonFinite;
    result.value = value;
    return result;
  }
  result.value = value;
  if (!has_point && !has_exponent) {
    result.kind = NumberKind::kInteger;
    long long integer = 0;
    auto [iptr, iec] = std::from_chars(first, last, integer);
    result.integer_overflow = iec != std::errc() || iptr != last;
  } else {
    result.kind = NumberKind::kReal;
  }
  return result;
}

// A quoted scalar or one tagged !!str: a string whatever it looks like.
bool isStringTagged(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == "!" || tag == "tag:yaml.org,2002:str";
}

bool isNullNode(const YAML::Node& node) { return !node.IsDefined() || node.IsNull(); }

std::string truncated(const std::string& text) {
  constexpr std::size_t kMax = 60;
  return text.size() <= kMax ? text : text.substr(0, kMax) + "...";
}

// How a value is shown after "got": numbers and bools as written, other scalars quoted,
// containers by their kind.
std::string describeValue(const YAML::Node& node) {
  if (isNullNode(node)) return "null";
  if (node.IsMap()) return node.size() == 0 ? "an empty map" : "a map";
  if (node.IsSequence()) {
    return node.size() == 0 ? "an empty sequence" : "a sequence of " + std::to_string(node.size());
  }
  const std::string& text = node.Scalar();
  if (isStringTagged(node)) {
    const bool looks_typed =
        parseNumber(text).kind != NumberKind::kNotNumber || text == "true" || text == "false";
    return "'" + truncated(text) + "'" + (looks_typed ? " (quoted, so a string)" : "");
  }
  if (parseNumber(text).kind != NumberKind::kNotNumber || text == "true" || text == "false") {
    return truncated(text);
  }
  return "'" + truncated(text) + "'";
}


std::string choicesText(const std::vector<std::string>& choices) {
  std::string text;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) text += ", ";
    text += "'" + choices[i] + "'";
  }
  return text;
}

// "a number in [0.5, 1]", "an integer > 0", "one of 'a', 'b'", ... (what follows "expected").
std::string expectedText(const ParamSpec& spec) {
  std::string text;
  const std::string bounds = describeBounds(spec);
  const auto with_bounds = [&bounds](const std::string& base) {
    if (bounds.empty()) return base;
    const bool in_interval = bounds[0] == '[' || bounds[0] == '(';
    return base + (in_interval ? " in " : " ") + bounds;
  };
  switch (spec.type()) {
    case ParamType::kBool:
      text = "true or false";
      break;
    case ParamType::kInt:
      text = with_bounds("an integer");
      break;
    case ParamType::kDouble:
      text = with_bounds("a number");
      break;
    case ParamType::kString:
      text = spec.choices().empty() ? "a string" : "one of " + choicesText(spec.choices());
      break;
    case ParamType::kVector: {
      text = spec.size() >= 0 ? "a sequence of " + std::to_string(spec.size()) + " numbers"
                              : std::string("a sequence of numbers");
      if (!bounds.empty()) text += ", each" + with_bounds("");
      break;
    }
    default:
      text = describe(spec.type());
      break;
  }
  if (spec.isNullable()) text += " or null";
  return text;
}

// What one entry of a kVector is expected to be.
std::string expectedEntryText(const ParamSpec& spec) {
  const std::string bounds = describeBounds(spec);
  if (bounds.empty()) return "a number";
  const bool in_interval = bounds[0] == '[' || bounds[0] == '(';
  return std::string("a number") + (in_interval ? " in " : " ") + bounds;
}

[[noreturn]] void throwExpected(const std::string& path, const std::string& expected,
                                const YAML::Node& got) {
  throw ConfigError(path, "expected " + expected + ", got " + describeValue(got));
}

std::string childPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string itemPath(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

bool withinBounds(const ParamSpec& spec, double value) {
  const bool lo_ok = spec.loExclusive() ? value > spec.lo() : value >= spec.lo();
  return lo_ok && value <= spec.hi();
}

// Checks one numeric scalar (a kInt, a kDouble or one entry of a kVector).
void checkNumber(const YAML::Node& node, const ParamSpec& spec, bool integer,
                 const std::string& expected, const std::string& path) {
  if (!node.IsScalar() || isStringTagged(node)) throwExpected(path, expected, node);
  const ParsedNumber number = parseNumber(node.Scalar());
  switch (number.kind) {
    case NumberKind::kNotNumber:
      throwExpected(path, expected, node);
    case NumberKind::kNonFinite:
      throw ConfigError(path, "expected " + expected + ", got " + truncated(node.Scalar()) +
                                  " (NaN and infinity are not allowed)");
    case NumberKind::kReal:
      if (integer) throwExpected(path, expected, node);
      break;
    case NumberKind::kInteger:
      if (integer && number.integer_overflow) {
        throw ConfigError(path, "expected " + expected + ", got " + truncated(node.Scalar()) +
                                    " (beyond a 64-bit integer)");
      }
      break;
  }
  if (!withinBounds(spec, number.value)) throwExpected(path, expected, node);
}

// ---------------------------------------------------------------------------------------------
// Unknown keys: the closest declared name by edit distance.

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> previous(b.size() + 1);
  std::vector<std::size_t> current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

// The declared name closest to `key` (case-insensitive Levenshtein distance at most a third of
// the longer name, and at least 1), or "" when none is close. Ties go to the first declared.
std::string closestName(const std::string& key, const std::vector<ParamSpec>& children) {
  const std::string key_lower = toLower(key);
  std::string best;
  std::size_t best_distance = 0;
  for (const ParamSpec& child : children) {
    const std::size_t distance = editDistance(key_lower, toLower(child.name()));
    const std::size_t limit =
        std::max<std::size_t>(1, std::max(key.size(), child.name().size()) / 3);
    if (distance <= limit && (best.empty() || distance < best_distance)) {
      best = child.name();
      best_distance = distance;
    }
  }
  return best;
}

std::string unknownKeyText(const std::string& key, const std::vector<ParamSpec>& children) {
  std::string text = "unknown key";
  const std::string suggestion = closestName(key, children);
  if (!suggestion.empty()) text += ", did you mean '" + suggestion + "'?";
  if (children.empty()) {
    text += " (no keys are allowed here)";
  } else {
    text += " (known keys:";
    for (std::size_t i = 0; i < children.size(); ++i) {
      text += (i == 0 ? " " : ", ") + children[i].name();
    }
    text += ")";
  }
  return text;
}

// The value of `key` in `map` by const iteration (yaml-cpp's non-const operator[] would insert).
YAML::Node findChild(const YAML::Node& map, const std::string& key) {
  for (YAML::const_iterator it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

std::string keyText(const YAML::Node& key) {
  if (key.IsScalar()) return key.Scalar();
  if (isNullNode(key)) return "~";
  return key.IsMap() ? "{...}" : "[...]";
}

// ---------------------------------------------------------------------------------------------
// Validation.

YAML::Node validateValue(const YAML::Node& node, const ParamSpec& spec, const std::string& path);

YAML::Node validateMap(const YAML::Node& node, const std::vector<ParamSpec>& children,
                       const std::string& path);

// The default of `spec`, parsed and validated like a written value.
YAML::Node defaultValue(const ParamSpec& spec, const std::string& path) {
  YAML::Node parsed;
  try {
    parsed = YAML::Load(*spec.defaultYaml());
  } catch (const YAML::Exception& e) {
    throw ConfigError(
        path, "the declared default '" + *spec.defaultYaml() + "' is not valid YAML: " + e.msg);
  }
  try {
    return validateValue(parsed, spec, path);
  } catch (const ConfigError& e) {
    throw ConfigError(e.keyPath(), "the declared default is invalid: " + e.expected());
  }
}

YAML::Node validateMap(const YAML::Node& node, const std::vector<ParamSpec>& children,
                       const std::string& path) {
  for (YAML::const_iterator it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) {
      throw ConfigError(childPath(path, keyText(it->first)),
                        "expected a plain key, got " + describeValue(it->first));
    }
    const std::string& key = it->first.Scalar();
    const bool declared = std::any_of(children.begin(), children.end(),
                                      [&key](const ParamSpec& c) { return c.name() == key; });
    if (!declared) throw ConfigError(childPath(path, key), unknownKeyText(key, children));
  }
  YAML::Node out(YAML::NodeType::Map);
  for (const ParamSpec& child : children) {
    const std::string child_path = childPath(path, child.name());
    const YAML::Node value = findChild(node, child.name());
    if (value.IsDefined()) {
      out.force_insert(child.name(), validateValue(value, child, child_path));
    } else if (child.isRequired()) {
      throw ConfigError(child_path, "missing required key (expected " + expectedText(child) + ")");
    } else if (child.defaultYaml()) {
      out.force_insert(child.name(), defaultValue(child, child_path));
    } else if ((child.type() == ParamType::kMap && !child.isNullable()) ||
               child.type() == ParamType::kDict) {
      out.force_insert(child.name(),
                       validateValue(YAML::Node(YAML::NodeType::Map), child, child_path));
    }
  }
  return out;
}

YAML::Node validateValue(const YAML::Node& node, const ParamSpec& spec, const std::string& path) {
  if (isNullNode(node)) {
    if (spec.isNullable() || spec.type() == ParamType::kAny)
      return YAML::Node(YAML::NodeType::Null);
    if (spec.type() != ParamType::kMap && spec.type() != ParamType::kDict) {
      throwExpected(path, expectedText(spec), node);
    }
    // A null map ("keyframe:" with nothing under it) is an empty map.
    return validateValue(YAML::Node(YAML::NodeType::Map), spec, path);
  }
  switch (spec.type()) {
    case ParamType::kBool:
      if (!node.IsScalar() || isStringTagged(node) ||
          (node.Scalar() != "true" && node.Scalar() != "false")) {
        throwExpected(path, expectedText(spec), node);
      }
      return YAML::Clone(node);
    case ParamType::kInt:
      checkNumber(node, spec, /*integer=*/true, expectedText(spec), path);
      return YAML::Clone(node);
    case ParamType::kDouble:
      checkNumber(node, spec, /*integer=*/false, expectedText(spec), path);
      return YAML::Clone(node);
    case ParamType::kString:
      if (!node.IsScalar()) throwExpected(path, expectedText(spec), node);
      if (!spec.choices().empty() && std::find(spec.choices().begin(), spec.choices().end(),
                                               node.Scalar()) == spec.choices().end()) {
        throwExpected(path, expectedText(spec), node);
      }
      return YAML::Clone(node);
    case ParamType::kVector: {
      if (!node.IsSequence()) throwExpected(path, expectedText(spec), node);
      if (spec.size() >= 0 && node.size() != static_cast<std::size_t>(spec.size())) {
        throwExpected(path, expectedText(spec), node);
      }
      const std::string entry_expected = expectedEntryText(spec);
      for (std::size_t i = 0; i < node.size(); ++i) {
        checkNumber(node[i], spec, /*integer=*/false, entry_expected, itemPath(path, i));
      }
      return YAML::Clone(node);
    }
    case ParamType::kStringList: {
      if (!node.IsSequence()) throwExpected(path, expectedText(spec), node);
      for (std::size_t i = 0; i < node.size(); ++i) {
        if (!node[i].IsScalar()) throwExpected(itemPath(path, i), "a string", node[i]);
      }
      return YAML::Clone(node);
    }
    case ParamType::kMap:
      if (!node.IsMap()) throwExpected(path, expectedText(spec), node);
      return validateMap(node, spec.children(), path);
    case ParamType::kDict: {
      if (!node.IsMap()) throwExpected(path, expectedText(spec), node);
      YAML::Node out(YAML::NodeType::Map);
      for (YAML::const_iterator it = node.begin(); it != node.end(); ++it) {
        if (!it->first.IsScalar()) {
          throw ConfigError(childPath(path, keyText(it->first)),
                            "expected a plain key, got " + describeValue(it->first));
        }
        const std::string& key = it->first.Scalar();
        const std::string entry_path = childPath(path, key);
        out.force_insert(key, spec.children().empty()
                                  ? YAML::Clone(it->second)
                                  : validateValue(it->second, spec.children()[0], entry_path));
      }
      return out;
    }
    case ParamType::kList: {
      if (!node.IsSequence()) throwExpected(path, expectedText(spec), node);
      YAML::Node out(YAML::NodeType::Sequence);
      for (std::size_t i = 0; i < node.size(); ++i) {
        out.push_back(spec.children().empty()
                          ? YAML::Clone(node[i])
                          : validateValue(node[i], spec.children()[0], itemPath(path, i)));
      }
      return out;
    }
    case ParamType::kAny:
      return YAML::Clone(node);
  }
  return YAML::Clone(node);
}

// ---------------------------------------------------------------------------------------------
// The --params table.

struct Row {
  std::string name, type, default_text, range, unit, doc;
};

std::string typeName(const ParamSpec& spec) {
  std::string text;
  switch (spec.type()) {
    case ParamType::kBool:
      text = "bool";
      break;
    case ParamType::kInt:
      text = "int";
      break;
    case ParamType::kDouble:
      text = "double";
      break;
    case ParamType::kString:
      text = "string";
      break;
    case ParamType::kVector:
      text = spec.size() >= 0 ? "vector[" + std::to_string(spec.size()) + "]" : "vector";
      break;
    case ParamType::kStringList:
      text = "string list";
      break;
    case ParamType::kMap:
      text = "map";
      break;
    case ParamType::kDict:
      text = "dict";
      break;
    case ParamType::kList:
      text = "list";
      break;
    case ParamType::kAny:
      text = "any";
      break;
  }
  if (spec.isNullable()) text += "|null";
  return text;
}

std::string oneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  return text;
}

void addRows(const ParamSpec& spec, const std::string& shown_name, int depth,
             std::vector<Row>& rows) {
  Row row;
  row.name = std::string(2 * depth, ' ') + shown_name;
  row.type = typeName(spec);
  row.default_text = spec.isRequired()    ? "(required)"
                     : spec.defaultYaml() ? oneLine(*spec.defaultYaml())
                                          : "-";
  if (!spec.choices().empty()) {
    row.range = "{";
    for (std::size_t i = 0; i < spec.choices().size(); ++i) {
      row.range += (i == 0 ? "" : ", ") + spec.choices()[i];
    }
    row.range += "}";
  } else {
    row.range = describeBounds(spec);
  }
  row.unit = spec.unitName();
  row.doc = oneLine(spec.doc());
  rows.push_back(row);
  switch (spec.type()) {
    case ParamType::kMap:
      for (const ParamSpec& child : spec.children()) addRows(child, child.name(), depth + 1, rows);
      break;
    case ParamType::kDict:
      if (!spec.children().empty()) addRows(spec.children()[0], "<key>", depth + 1, rows);
      break;
    case ParamType::kList:
      if (!spec.children().empty()) addRows(spec.children()[0], "[item]", depth + 1, rows);
      break;
    default:
      break;
  }
}

}  // namespace

YAML::Node validateParameters(const YAML::Node& node, const ParamSchema& schema,
                              const std::string& path) {
  if (isNullNode(node)) return validateMap(YAML::Node(YAML::NodeType::Map), schema, path);
  if (!node.IsMap()) throwExpected(path, "a map", node);
  return validateMap(node, schema, path);
}

std::string formatParameters(const ParamSchema& schema) {
  if (schema.empty()) return "(no parameters)\n";
  std::vector<Row> rows;
  rows.push_back({"name", "type", "default", "range", "unit", "doc"});
  for (const ParamSpec& spec : schema) addRows(spec, spec.name(), 0, rows);
  std::size_t widths[5] = {0, 0, 0, 0, 0};
  for (const Row& row : rows) {
    const std::string* cells[5] = {&row.name, &row.type, &row.default_text, &row.range, &row.unit};
    for (int c = 0; c < 5; ++c) widths[c] = std::max(widths[c], cells[c]->size());
  }
  std::string out;
  for (const Row& row : rows) {
    const std::string* cells[5] = {&row.name, &row.type, &row.default_text, &row.range, &row.unit};
    std::string line;
    for (int c = 0; c < 5; ++c) {
      line += *cells[c];
      line += std::string(widths[c] - cells[c]->size() + 2, ' ');
    }
    line += row.doc;
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}


std::string formatParamNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  if (value == std::floor(value) && std::fabs(value) < 1e15) {
    std::snprintf(buffer, sizeof(buffer), "%.0f", value);  // 1000, not 1e+03
    return buffer;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

std::string describeBounds(const ParamSpec& spec) {
  const bool has_lo = std::isfinite(spec.lo());
  const bool has_hi = std::isfinite(spec.hi());
  if (has_lo && has_hi) {
    return std::string(spec.loExclusive() ? "(" : "[") + formatParamNumber(spec.lo()) + ", " +
           formatParamNumber(spec.hi()) + "]";
  }
  if (has_lo) {
    return std::string(spec.loExclusive() ? "> " : ">= ") + formatParamNumber(spec.lo());
  }
  if (has_hi) return "<= " + formatParamNumber(spec.hi());
  return "";
}

}  // namespace vilog
