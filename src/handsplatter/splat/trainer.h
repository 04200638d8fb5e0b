// Trains a splat cloud on a Dataset (dataset.h): 3DGS's recipe with CPU-sized defaults.
//
//   loss = 0.8 L1 + 0.2 (1 - SSIM)  [+ alpha_weight |alpha - mask|  + flatten_weight min scale]
//   Adam, learning rates of 3DGS (means scaled by the scene extent, decaying 100x), SH degree
//   raised in steps, clone/split/prune densification (densify.h), optional coarse-to-fine.
//
// With masks, every step composites the photo onto a random background colour outside the
// mask and renders with that same background: only a transparent background reproduces all of
// them, so no splat survives off the hand and alpha learns the mask (as nerfstudio and gsplat
// do); the alpha term says the same directly. The flattening term (the smallest scale, as in
// 2DGS-style surface methods) makes splats discs on the surface, so their means sit on it.
//
// Deterministic for a seed and a thread count (hs::thread_count()).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "handsplatter/core/describe.h"
#include "handsplatter/io/splat_ply.h"
#include "handsplatter/splat/dataset.h"
#include "handsplatter/splat/densify.h"
#include "handsplatter/splat/init.h"

namespace hs::splat {

struct TrainOptions {
  int iterations = 3000;
  int sh_degree = 3;
  std::uint64_t seed = 0;
  int holdout_every = 8;          // 0: train on every frame
  int downscales = 2;             // coarse-to-fine: start at 1/4 size, full size from 30%
  double ssim_weight = 0.2;
  double alpha_weight = 0.1;      // with masks only
  // x extent^-1 mean min scale; 0 disables. 5 measured best on the synthetic capture
  // (BENCHMARKS.md: median mean-to-surface distance 3.5 -> 1.1 mm with the threshold below).
  double flatten_weight = 5.0;
  // 3DGS learning rates; means in units of the scene extent.
  double lr_means = 1.6e-4, lr_means_final = 1.6e-6;
  double lr_log_scales = 5e-3, lr_rotations = 1e-3, lr_opacity = 2.5e-2;
  double lr_sh_dc = 2.5e-3;       // higher orders / 20
  int densify_from = 300, densify_every = 100;
  double densify_until = 0.5;     // fraction of the iterations
  // Opacities are reset every this share of the iterations while densifying (3DGS: 3000 of
  // 30000); the prune that follows removes what the views do not need, e.g. splats left inside
  // the hand by the volume-filling initialisation. 0: never.
  double opacity_reset_share = 0.1;
  // Half 3DGS's 2e-4: at 2e-4 the synthetic capture hardly densified (20k -> 21k splats).
  DensifyOptions densify{.grad_threshold = 1e-4f};
  InitOptions init{};

  // hs::UsageError naming the option for an out-of-range value.
  void validate() const;
};
HS_DESCRIBE(TrainOptions, iterations, sh_degree, seed, holdout_every, downscales, ssim_weight, alpha_weight, flatten_weight, lr_means, lr_means_final, lr_log_scales, lr_rotations, lr_opacity, lr_sh_dc, densify_from, densify_every, densify_until, opacity_reset_share, densify, init)

struct TrainStats {
  double seconds = 0;
  int iterations = 0;
  double final_loss = 0;         // mean over the last 100 steps
  std::size_t splats = 0;
  double last_iterations_per_second = 0;  // over the last 10% of the steps (full size)
};

// `on_step(step, loss, splats, it_per_s)` is called after every step (for a progress bar).
SplatCloud train(const Dataset& data, const TrainOptions& options, TrainStats* stats = nullptr,
                 const std::function<void(int, double, std::size_t, double)>& on_step = {});

}  // namespace hs::splat
