// Key functions of the SDK's interfaces: defined here, in the SDK library, so that their
// vtables and type information exist once and are shared by the kernel and every plugin.
#include "vilog/elastic_policy.h"
#include "vilog/factor.h"
#include "vilog/graph_access.h"
#include "vilog/logger.h"
#include "vilog/plugin.h"
#include "vilog/sensor_plugin.h"
#include "vilog/service.h"
#include "vilog/services/depth_provider.h"
#include "vilog/services/imu_propagation.h"
#include "vilog/source_plugin.h"
#include "vilog/state_registry.h"

namespace vilog {

Factor::Factor(Modality modality, KeyframeId keyframe, int residual_dim,
               std::vector<std::string> blocks)
    : modality_(modality),
      keyframe_(keyframe),
      residual_dim_(residual_dim),
      blocks_(std::move(blocks)) {}
Factor::~Factor() = default;

Plugin::~Plugin() = default;
Logger::~Logger() = default;
Service::~Service() = default;
ServiceRegistry::~ServiceRegistry() = default;
StateRegistry::~StateRegistry() = default;
GraphAccess::~GraphAccess() = default;
WindowBatch::~WindowBatch() = default;
MarginalizationBatch::~MarginalizationBatch() = default;

const char* toString(PluginKind kind) {
  switch (kind) {
    case PluginKind::kSensor: return "sensor";
    case PluginKind::kPolicy: return "policy";
    case PluginKind::kSource: return "source";
  }
  return "unknown";
}

}  // namespace vilog

namespace vilog {
SensorPlugin::~SensorPlugin() = default;
ElasticPolicy::~ElasticPolicy() = default;
SourcePlugin::~SourcePlugin() = default;
ImuPropagation::~ImuPropagation() = default;

std::size_t ImuPropagation::navStatesAt(const Timestamp* stamps, std::size_t count,
                                        NavSample* out) const {
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0 && stamps[i] < stamps[i - 1]) return i;
    if (!navStateAt(stamps[i], out[i])) return i;
  }
  return count;
}
DepthProvider::~DepthProvider() = default;
}  // namespace vilog
