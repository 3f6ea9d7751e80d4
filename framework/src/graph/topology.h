#pragma once
#include <set>
#include <string>

#include "vilog/ids.h"

namespace vilog::kernel {

/// The topology string of a set of active modalities: the letters in the canonical order
/// L, V, I, G, then any other letter in ascending order; the prior 'P' is never part of it
/// ("LVIG", "VI", "I"; "" when nothing is active).
std::string topologyString(const std::set<Modality>& active);

}  // namespace vilog::kernel
