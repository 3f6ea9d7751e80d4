#include "graph/service_registry.h"

#include <stdexcept>

namespace vilog::kernel {

void ServiceRegistryImpl::offer(const std::string& name, std::shared_ptr<Service> service) {
  if (name.empty()) throw std::invalid_argument("service registry: empty service name");
  if (!service) throw std::invalid_argument("service registry: null service '" + name + "'");
  if (!services_.emplace(name, std::move(service)).second) {
    throw std::invalid_argument("service registry: service '" + name + "' is already offered");
  }
}

std::shared_ptr<Service> ServiceRegistryImpl::find(const std::string& name) const {
  const auto it = services_.find(name);
  return it == services_.end() ? nullptr : it->second;
}

}  // namespace vilog::kernel
