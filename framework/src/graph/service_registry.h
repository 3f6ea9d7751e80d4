#pragma once
#include <map>
#include <memory>
#include <string>

#include "vilog/service.h"

namespace vilog::kernel {

/// The kernel's ServiceRegistry: services offered by the plugins of one run, by name. Offering a
/// name twice throws std::invalid_argument naming it; find() of an absent name gives nullptr
/// (a missing service is not an error: the consumer falls back). Services are held by
/// shared_ptr, whose deleter (set by the plugin host) keeps the offering library loaded.
class ServiceRegistryImpl final : public vilog::ServiceRegistry {
 public:
  void offer(const std::string& name, std::shared_ptr<Service> service) override;
  std::shared_ptr<Service> find(const std::string& name) const override;

  /// Drops every service (before the plugins that offered them are destroyed).
  void clear() { services_.clear(); }

 private:
  std::map<std::string, std::shared_ptr<Service>> services_;
};

}  // namespace vilog::kernel
