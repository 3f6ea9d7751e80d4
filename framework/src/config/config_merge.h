#pragma once
#include "config/config_document.h"

namespace vilog::kernel {

/// Merges `over` (an including file) onto `base` (what it includes) and returns a new document
/// (deep copies; neither input changes), named after `over`:
///  - maps are merged key by key, recursively, at every depth; `over` wins;
///  - any other value of `over` (a scalar, a sequence) replaces the base value whole — sequences
///    are not concatenated;
///  - a null in `over` for a key the base has removes that key, at every depth, whatever the
///    base value was (`sensors.cam0: null` drops a sensor; `policy.confidence: ~` falls back to
///    the plugin's default). A null for a key the base does not have is kept as null;
///  - keys keep the base's order, then `over`'s new keys in `over`'s order;
///  - each key path's origin is that of the value that won; a map merged from both sides takes
///    `over`'s line for its own key.
/// Both roots must be maps.
ConfigDocument mergeConfigDocuments(const ConfigDocument& base, const ConfigDocument& over);

}  // namespace vilog::kernel
