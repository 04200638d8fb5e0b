#include "handsplatter/splat/trainer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "handsplatter/splat/metrics.h"
#include "handsplatter/splat/random_splats.h"
#include "handsplatter/splat/rasterize.h"

namespace hs::splat {
namespace {

// A camera at `centre` looking at the origin, y down (COLMAP convention).
Rigid3 look_at_origin(const Eigen::Vector3d& centre) {
  const Eigen::Vector3d z = (-centre).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitY().cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.row(0) = x, r.row(1) = y, r.row(2) = z;
  return Rigid3::from_matrix(r, -r * centre);
}

// Photos of a known splat scene rendered by our own renderer, from a ring of cameras: training
// must recover views it did not see. No COLMAP points, so initialisation is random.
Dataset ring_dataset(int views, int width, int height, bool with_masks) {
  RandomSplatOptions o;
  o.count = 150;
  o.radius = 0.7;
  o.log_scale_min = -2.5, o.log_scale_max = -1.5;
  o.opacity_logit_min = 1, o.opacity_logit_max = 4;
  o.sh_degree = 1;
  o.seed = 17;
  const SplatCloud truth = random_splats(o);
  Dataset data;
  RenderOutput out;
  RasterState state;
  for (int i = 0; i < views; ++i) {
    const double a = 2 * M_PI * i / views;
    const Eigen::Vector3d centre(4 * std::cos(a), 0.6 * std::sin(3 * a), 4 * std::sin(a));
    Frame f;
    f.name = "view_" + std::to_string(i);
    f.view = make_view(make_pinhole(1.2 * width, 1.2 * width, width / 2.0, height / 2.0, width, height),
                       look_at_origin(centre), f.name);
    RenderSettings settings;
    settings.background = {0.2f, 0.3f, 0.4f};
    render(truth, f.view, settings, out, state);
    f.rgb = cv::Mat(height, width, CV_8UC3);
    for (std::size_t p = 0; p < out.rgb.size(); ++p) f.rgb.data[p] = static_cast<std::uint8_t>(std::lround(255 * std::clamp(out.rgb[p], 0.f, 1.f)));
    if (with_masks) {
      f.mask = cv::Mat(height, width, CV_8UC1);
      for (std::size_t p = 0; p < out.alpha.size(); ++p) f.mask.data[p] = out.alpha[p] > 0.5f ? 255 : 0;
    }
    data.frames.push_back(f);
  }
  return data;
}

TrainOptions quick_options() {
  TrainOptions o;
  o.iterations = 300;
  o.holdout_every = 4;
  o.sh_degree = 1;
  o.init.random_points = 2000;
  o.densify_from = 50;
  o.densify_every = 50;
  o.opacity_reset_share = 0;
  o.downscales = 1;
  o.seed = 3;
  return o;
}

TEST(Trainer, LearnsHeldOutViews) {
  const Dataset data = ring_dataset(12, 64, 48, false);
  const TrainOptions options = quick_options();
  TrainStats stats;
  const SplatCloud splats = train(data, options, &stats);
  const auto held_out = evaluation_frames(data, options.holdout_every);
  ASSERT_EQ(held_out.size(), 3u);
  // The background is a constant the splats must reproduce; compare on the full image.
  const EvalResult result = evaluate(splats, data, held_out, Eigen::Vector3f::Zero());
  // A constant grey image scores ~12 dB here; 300 CPU steps reach ~24 dB on unseen views.
  EXPECT_GT(result.mean_psnr, 20.0);
  EXPECT_GT(result.mean_ssim, 0.6);
  EXPECT_GT(stats.splats, 0u);
  EXPECT_LE(stats.splats, options.densify.max_splats);
}

TEST(Trainer, MasksMakeTheBackgroundTransparent) {
  const Dataset data = ring_dataset(12, 64, 48, true);
  TrainOptions options = quick_options();
  const SplatCloud splats = train(data, options);
  RenderOutput out;
  RasterState state;
  double outside = 0, inside = 0;
  int n_out = 0, n_in = 0;
  for (const std::size_t i : evaluation_frames(data, options.holdout_every)) {
    render(splats, data.frames[i].view, {}, out, state);
    for (std::size_t p = 0; p < out.alpha.size(); ++p) {
      if (data.frames[i].mask.data[p]) inside += out.alpha[p], ++n_in;
      else outside += out.alpha[p], ++n_out;
    }
  }
  EXPECT_GT(inside / n_in, 0.8);
  EXPECT_LT(outside / n_out, 0.1);
}

// The masked ring scene with 1200 grey "COLMAP points" on a 10 x 120 grid at height y.
Dataset ring_with_points(float spacing, float y) {
  Dataset data = ring_dataset(8, 40, 30, true);
  for (int i = 0; i < 1200; ++i) {
    data.points.emplace_back(spacing * (i % 10), y, spacing * (i / 10));
    data.colors.push_back({9, 9, 9});
  }
  return data;
}

TEST(Init, MasksDropColmapPointsOffTheHand) {
  // 1200 points high above the scene: every camera sees them outside its mask.
  Dataset data = ring_with_points(0.01f, 1.2f);
  InitOptions options;
  options.random_points = 300;
  std::mt19937_64 rng(1);
  const std::vector<std::size_t> frames = training_frames(data, 0);
  // With masks they are all dropped, leaving too few: the random hull initialisation instead.
  EXPECT_EQ(initial_splats(data, frames, options, rng).size(), 300u);
  for (Frame& f : data.frames) f.mask.release();
  // Without masks every COLMAP point is used.
  EXPECT_EQ(initial_splats(data, frames, options, rng).size(), 1200u);
}

TEST(Init, MasksTopUpColmapPointsOnTheHandWithHullPoints) {
  // 1200 points at the scene's centre, which every mask covers: kept, then topped up.
  const Dataset data = ring_with_points(0.001f, 0.f);
  InitOptions options;
  options.random_points = 2000;
  std::mt19937_64 rng(1);
  const SplatCloud s = initial_splats(data, training_frames(data, 0), options, rng);
  ASSERT_EQ(s.size(), 2000u);
  for (int i = 0; i < 1200; ++i) {
    EXPECT_EQ(s.means[3 * i], data.points[i].x());
    EXPECT_EQ(s.means[3 * i + 2], data.points[i].z());
  }
}

TEST(Trainer, DeterministicForASeed) {
  const Dataset data = ring_dataset(8, 40, 30, false);
  TrainOptions options = quick_options();
  options.iterations = 60;
  const SplatCloud a = train(data, options), b = train(data, options);
  EXPECT_EQ(a.means, b.means);
  EXPECT_EQ(a.sh, b.sh);
  options.seed = 4;
  const SplatCloud c = train(data, options);
  EXPECT_NE(a.means, c.means);
}

}  // namespace
}  // namespace hs::splat
