#include "graph/topology.h"

namespace vilog::kernel {

std::string topologyString(const std::set<Modality>& active) {
  std::string out;
  const std::string canonical = {modality::kLidar, modality::kVisual, modality::kImu,
                                 modality::kGnss};
  for (char letter : canonical) {
    if (active.count(letter)) out += letter;
  }
  for (Modality letter : active) {
    if (letter != modality::kPrior && canonical.find(letter) == std::string::npos) out += letter;
  }
  return out;
}

}  // namespace vilog::kernel
