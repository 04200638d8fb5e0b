// The bench tools' `--methods T+R,...` list (e.g. "robust+none,robust+handfit"): each item a
// joint-estimation method as pipeline/joint_estimation.h names it.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "handsplatter/core/error.h"
#include "handsplatter/pipeline/joint_estimation.h"

namespace hs::bench {

// hs::UsageError naming the item and the flag for a word that is not a method.
inline std::vector<EstimationMethod> parse_methods(const std::string& list) {
  std::vector<EstimationMethod> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    const auto m = estimation_method_from_name(item);
    if (!m) throw UsageError("not a method (triangulation+refinement): " + item, "--methods");
    out.push_back(*m);
  }
  return out;
}

}  // namespace hs::bench
