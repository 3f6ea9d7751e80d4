#pragma once
#include <stdexcept>
#include <string>

namespace vilog::kernel {

/// A plugin cannot be provided as asked: its file was refused (ABI record, duplicate name), no
/// plugin of that name was found, it is of another kind than asked for, or its factory failed.
/// The message names the file (when there is one) and the reason. The `run` command turns it
/// into a configuration error (exit 2) on the config key that named the plugin.
class PluginError : public std::runtime_error {
 public:
  /// A problem with no particular file (e.g. an unknown plugin name).
  explicit PluginError(const std::string& message);
  /// A problem with one file: the message reads "<file>: <reason>".
  PluginError(std::string file, std::string reason);
  ~PluginError() override;

  /// The library the problem is about; empty when there is none.
  const std::string& file() const { return file_; }
  /// The message without the file.
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string reason_;
};

/// Plugin code threw something other than vilog::ConfigError / vilog::InputError while it was
/// running (see callPlugin). The message names the plugin, the call and the plugin's own
/// message, copied: the exception object of the plugin is gone by the time this is seen, so it
/// stays valid after the library is unloaded.
class PluginCallError : public std::runtime_error {
 public:
  PluginCallError(std::string plugin, std::string call, std::string message);
  ~PluginCallError() override;

  const std::string& plugin() const { return plugin_; }
  const std::string& call() const { return call_; }
  const std::string& message() const { return message_; }

 private:
  std::string plugin_;
  std::string call_;
  std::string message_;
};

}  // namespace vilog::kernel
