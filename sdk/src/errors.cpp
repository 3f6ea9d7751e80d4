#include "vilog/errors.h"

namespace vilog {
namespace {

std::string composeConfigMessage(const std::string& location, const std::string& key_path,
                                 const std::string& expected) {
  std::string message;
  if (!location.empty()) message += location + ": ";
  message += key_path.empty() ? std::string("config") : "key '" + key_path + "'";
  message += ": " + expected;
  return message;
}

}  // namespace

ConfigError::ConfigError(std::string key_path, std::string expected)
    : ConfigError(std::move(key_path), std::move(expected), std::string()) {}

ConfigError::ConfigError(std::string key_path, std::string expected, std::string location)
    : std::runtime_error(composeConfigMessage(location, key_path, expected)),
      key_path_(std::move(key_path)),
      expected_(std::move(expected)),
      location_(std::move(location)) {}

ConfigError::~ConfigError() = default;

InputError::InputError(const std::string& what) : std::runtime_error(what) {}

InputError::~InputError() = default;

}  // namespace vilog
