// Adaptive density control of 3DGS (Kerbl et al. 2023, sec. 5.2): clone small splats and split
// large ones where the image-space position gradient is large, prune transparent ones, and
// periodically reset opacities; here with a hard budget on the splat count.
//
// Why this and not an MCMC-style fixed budget: on a 2-core CPU the cost of a step grows with the
// splat count, and clone/split spends splats only where the image is still wrong (the hand's
// edges and texture), so a small cloud reaches the quality sooner than a budget spread from the
// start; the budget here only caps the worst case. It also keeps the well-understood 3DGS
// defaults (thresholds below) meaningful.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "handsplatter/core/describe.h"
#include "handsplatter/io/splat_ply.h"
#include "handsplatter/splat/adam.h"

namespace hs::splat {

struct DensifyOptions {
  float grad_threshold = 2e-4f;     // mean |dL/d mean| in NDC units (3DGS)
  float percent_dense = 0.01f;      // splats larger than this x extent split, smaller clone
  float prune_opacity = 0.005f;
  float max_world_size = 0.1f;      // x extent; larger splats are pruned (after a reset)
  std::size_t max_splats = 200000;  // budget: the largest gradients win
};
HS_DESCRIBE(DensifyOptions, grad_threshold, percent_dense, prune_opacity, max_world_size, max_splats)

// Accumulated image-space gradient statistics between densification steps.
struct DensifyStats {
  std::vector<float> grad_sum;   // [N] sum over views of |dL/d mean_ndc|
  std::vector<float> seen;       // [N] views in which the splat was visible

  void reset(std::size_t n);
  // v_mean2d [N, 2] in pixels from v_render; visible [N]; NDC spans the image as 2 units.
  void add(const std::vector<float>& v_mean2d, const std::vector<bool>& visible, int width,
           int height);
};

struct DensifyCounts {
  std::size_t cloned = 0, split = 0, pruned = 0;
};

// One densification step on `splats` and its Adam moments; `extent` is the scene radius.
DensifyCounts densify(SplatCloud& splats, Adam& adam, const DensifyStats& stats, float extent,
                      bool prune_large, const DensifyOptions& options, std::mt19937_64& rng);

// Caps every opacity at 0.01 and clears its Adam moments (3DGS's opacity reset).
void reset_opacities(SplatCloud& splats, Adam& adam);

}  // namespace hs::splat
