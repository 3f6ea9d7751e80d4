#pragma once
#include <memory>
#include <string>

#include "vilog/export.h"

namespace vilog {

/// A typed interface one plugin offers and another may use without knowing who offers it
/// (vilog/services/). A missing service is not an error: the consumer falls back.
class VILOG_API Service {
 public:
  virtual ~Service();
};

/// Where services are offered and found, by name (each service interface has a `kName`).
class VILOG_API ServiceRegistry {
 public:
  virtual ~ServiceRegistry();
  /// Offers `service` under `name`; throws std::invalid_argument if the name is taken.
  virtual void offer(const std::string& name, std::shared_ptr<Service> service) = 0;
  /// The service of that name, or nullptr.
  virtual std::shared_ptr<Service> find(const std::string& name) const = 0;

  /// The service as its interface type T (T::kName), or nullptr when absent or of another type.
  template <class T>
  std::shared_ptr<T> get() const {
    return std::dynamic_pointer_cast<T>(find(T::kName));
  }
};

}  // namespace vilog
