#include "handsplatter/splat/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "handsplatter/core/error.h"
#include "handsplatter/splat/adam.h"
#include "handsplatter/splat/rasterize.h"
#include "handsplatter/splat/ssim.h"

namespace hs::splat {
namespace {

constexpr int kMinLevelSize = 16;  // px: coarser levels stop here
// Coarse-to-fine reaches full size after this share of the iterations.
constexpr double kCoarseShare = 0.3;
// The SH degree goes up by one every this share of the iterations (3DGS: 1000 of 30000 steps,
// reached at 10%; a short CPU run lets the DC colour settle longer first).
constexpr double kShStepShare = 0.1;

struct Level {
  View view;
  std::vector<float> rgb;   // [H, W, 3]
  std::vector<float> mask;  // [H, W] 0/1, empty without masks
};

std::vector<Level> pyramid(const Frame& frame, int downscales) {
  std::vector<Level> levels;
  for (int l = 0; l <= downscales; ++l) {
    const int div = 1 << l;
    const int w = std::max(kMinLevelSize, frame.view.width / div);
    const int h = std::max(kMinLevelSize, frame.view.height / div);
    Level level;
    level.view = frame.view.resized(w, h);
    cv::Mat rgb = frame.rgb;
    if (w != rgb.cols || h != rgb.rows) cv::resize(frame.rgb, rgb, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    level.rgb = to_float_rgb(rgb);
    if (!frame.mask.empty()) {
      cv::Mat mask = frame.mask;
      if (w != mask.cols || h != mask.rows) cv::resize(frame.mask, mask, cv::Size(w, h), 0, 0, cv::INTER_AREA);
      level.mask.resize(static_cast<std::size_t>(w) * h);
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) level.mask[static_cast<std::size_t>(y) * w + x] = mask.at<std::uint8_t>(y, x) / 255.f;
      }
    }
    levels.push_back(std::move(level));
  }
  return levels;
}

// Adds the flattening term's gradient: weight * mean over splats of the smallest scale.
double flatten(const SplatCloud& splats, double weight, SplatCloud& grads) {
  if (weight <= 0 || splats.size() == 0) return 0;
  const double per = weight / static_cast<double>(splats.size());
  double loss = 0;
  for (std::size_t i = 0; i < splats.size(); ++i) {
    const float* s = &splats.log_scales[3 * i];
    const int k = static_cast<int>(std::min_element(s, s + 3) - s);
    const double scale = std::exp(s[k]);
    loss += per * scale;
    grads.log_scales[3 * i + k] += static_cast<float>(per * scale);
  }
  return loss;
}

}  // namespace

void TrainOptions::validate() const {
  if (iterations < 1) throw OptionError("training needs at least 1 iteration", &iterations, "TrainOptions::iterations");
  if (sh_degree < 0 || sh_degree > kMaxShDegree) throw OptionError("the spherical-harmonics degree must be 0..3", &sh_degree, "TrainOptions::sh_degree");
  if (holdout_every < 0 || holdout_every == 1) throw UsageError("the hold-out interval must be 0 (none) or >= 2", std::to_string(holdout_every));
  if (downscales < 0 || downscales > 4) throw UsageError("coarse-to-fine downscales must be 0..4", std::to_string(downscales));
  if (!(opacity_reset_share >= 0 && opacity_reset_share <= 1)) throw UsageError("the opacity reset share must be in [0, 1]", std::to_string(opacity_reset_share));
  if (densify.max_splats < 1) throw UsageError("the splat budget must be at least 1", "max_splats");
}

SplatCloud train(const Dataset& data, const TrainOptions& options, TrainStats* stats_out,
                 const std::function<void(int, double, std::size_t, double)>& on_step) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::size_t> frames = training_frames(data, options.holdout_every);
  if (frames.empty()) throw Error("no frames left to train on after holding out every " +
                                  std::to_string(options.holdout_every) + "th", data.frames.front().name);
  std::mt19937_64 rng(options.seed);
  InitOptions init = options.init;
  init.sh_degree = options.sh_degree;
  SplatCloud splats = initial_splats(data, frames, init, rng);
  const double extent = camera_extent(data, frames);
  const bool masked = !data.frames[frames.front()].mask.empty();
  std::vector<std::vector<Level>> levels;
  for (const std::size_t i : frames) levels.push_back(pyramid(data.frames[i], options.downscales));

  Adam adam;
  adam.reset(splats);
  DensifyStats densify_stats;
  densify_stats.reset(splats.size());
  RenderOutput out;
  RasterState state;
  SplatCloud grads;
  std::vector<float> target, v_rgb, v_alpha, v_ssim, v_mean2d;
  std::vector<bool> visible;
  std::vector<std::size_t> order(frames.size());
  std::iota(order.begin(), order.end(), 0);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  const int densify_until = static_cast<int>(options.densify_until * options.iterations);
  const int reset_every = static_cast<int>(options.opacity_reset_share * options.iterations);
  const int sh_every = std::max(1, static_cast<int>(kShStepShare * options.iterations));
  const int coarse_every =
      options.downscales > 0 ? std::max(1, static_cast<int>(kCoarseShare * options.iterations / options.downscales)) : 1;
  std::deque<double> recent_loss;
  std::deque<std::chrono::steady_clock::time_point> recent_time;
  double rate = 0;

  for (int step = 0; step < options.iterations; ++step) {
    if (step % frames.size() == 0) std::shuffle(order.begin(), order.end(), rng);
    const int level_index = std::max(0, options.downscales - step / coarse_every);
    const Level& level = levels[order[step % frames.size()]][level_index];
    const int w = level.view.width, h = level.view.height;
    const std::size_t pixels = static_cast<std::size_t>(w) * h;

    RenderSettings settings;
    settings.sh_degree = std::min(options.sh_degree, step / sh_every);
    target = level.rgb;
    if (masked) {
      settings.background = {unit(rng), unit(rng), unit(rng)};
      for (std::size_t p = 0; p < pixels; ++p) {
        for (int c = 0; c < 3; ++c) {
          target[3 * p + c] = level.mask[p] * target[3 * p + c] + (1 - level.mask[p]) * settings.background[c];
        }
      }
    }
    render(splats, level.view, settings, out, state);

    const double n = static_cast<double>(3 * pixels);
    const float l1_grad = static_cast<float>((1 - options.ssim_weight) / n);
    double loss = 0;
    v_rgb.resize(3 * pixels);
    for (std::size_t i = 0; i < 3 * pixels; ++i) {
      const float d = out.rgb[i] - target[i];
      loss += std::abs(d);
      v_rgb[i] = d > 0 ? l1_grad : (d < 0 ? -l1_grad : 0.f);
    }
    loss *= (1 - options.ssim_weight) / n;
    if (options.ssim_weight > 0) {
      loss += options.ssim_weight * (1 - ssim(out.rgb, target, w, h, 3, &v_ssim));
      for (std::size_t i = 0; i < 3 * pixels; ++i) v_rgb[i] -= static_cast<float>(options.ssim_weight) * v_ssim[i];
    }
    v_alpha.clear();
    if (masked && options.alpha_weight > 0) {
      v_alpha.resize(pixels);
      const float g = static_cast<float>(options.alpha_weight / pixels);
      for (std::size_t p = 0; p < pixels; ++p) {
        const float d = out.alpha[p] - level.mask[p];
        loss += options.alpha_weight * std::abs(d) / pixels;
        v_alpha[p] = d > 0 ? g : (d < 0 ? -g : 0.f);
      }
    }
    v_render(splats, state, v_rgb, v_alpha, grads, &v_mean2d);
    loss += flatten(splats, options.flatten_weight / extent, grads);

    const double progress = static_cast<double>(step) / options.iterations;
    LearningRates lr;
    lr.means = static_cast<float>(extent * options.lr_means *
                                  std::pow(options.lr_means_final / options.lr_means, progress));
    lr.log_scales = static_cast<float>(options.lr_log_scales);
    lr.rotations = static_cast<float>(options.lr_rotations);
    lr.opacity_logits = static_cast<float>(options.lr_opacity);
    lr.sh_dc = static_cast<float>(options.lr_sh_dc);
    lr.sh_rest = static_cast<float>(options.lr_sh_dc / 20);
    adam.step(splats, grads, lr);

    if (step < densify_until) {
      visible.resize(splats.size());
      for (std::size_t i = 0; i < splats.size(); ++i) visible[i] = state.projections[i].visible;
      densify_stats.add(v_mean2d, visible, w, h);
      if (step >= options.densify_from && (step + 1) % options.densify_every == 0) {
        densify(splats, adam, densify_stats, static_cast<float>(extent),
                reset_every > 0 && step >= reset_every, options.densify, rng);
        densify_stats.reset(splats.size());
      }
      if (reset_every > 0 && (step + 1) % reset_every == 0) {
        reset_opacities(splats, adam);
      }
    }

    recent_loss.push_back(loss);
    if (recent_loss.size() > 100) recent_loss.pop_front();
    const auto now = std::chrono::steady_clock::now();
    recent_time.push_back(now);
    const std::size_t window = std::max<std::size_t>(10, options.iterations / 10);
    if (recent_time.size() > window) recent_time.pop_front();
    if (recent_time.size() > 1) {
      rate = (recent_time.size() - 1) / std::chrono::duration<double>(recent_time.back() - recent_time.front()).count();
    }
    if (on_step) on_step(step + 1, loss, splats.size(), rate);
  }
  if (stats_out != nullptr) {
    stats_out->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats_out->iterations = options.iterations;
    stats_out->final_loss = std::accumulate(recent_loss.begin(), recent_loss.end(), 0.0) / recent_loss.size();
    stats_out->splats = splats.size();
    stats_out->last_iterations_per_second = rate;
  }
  return splats;
}

}  // namespace hs::splat
