#include "handsplatter/splat/rasterize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <tuple>

#include "handsplatter/splat/random_splats.h"
#include "handsplatter/splat/reference.h"

namespace hs::splat {
namespace {

// A camera near the origin looking down +z at splats around (0, 0, 3); the principal point is
// off-centre and the image size not a multiple of 16, so edge tiles and offsets are exercised.
View test_view(int width, int height, double focal) {
  const Rigid3 cam_from_world(Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, 0.5).normalized())),
                              Eigen::Vector3d(0.1, -0.05, 0.2));
  return make_view(make_pinhole(focal, focal * 1.05, width * 0.5 + 0.7, height * 0.5 - 0.4, width, height),
                   cam_from_world, "test");
}

RandomSplatOptions scene(std::size_t count, std::uint64_t seed) {
  RandomSplatOptions o;
  o.count = count;
  o.centre = {0, 0, 3};
  o.seed = seed;
  return o;
}

struct ScopedThreads {
  explicit ScopedThreads(int n) { setenv("HANDSPLATTER_THREADS", std::to_string(n).c_str(), 1); }
  ~ScopedThreads() { unsetenv("HANDSPLATTER_THREADS"); }
};

// Float against double over tens of blended layers: each layer adds a few float roundings of
// values <= 1 (~1e-7 each), the fast exp is within 2 ulp; 1e-5 leaves a 10x margin.
constexpr double kMatchTolerance = 1e-5;

void expect_matches_reference(const SplatCloud& splats, const View& view, const RenderSettings& settings) {
  RenderOutput out;
  RasterState state;
  render(splats, view, settings, out, state);
  const ReferenceImage ref = render_reference(splats, view, settings);
  ASSERT_EQ(out.rgb.size(), ref.rgb.size());
  ASSERT_EQ(out.alpha.size(), ref.alpha.size());
  double rgb_err = 0, alpha_err = 0, depth_err = 0, alpha_sum = 0;
  for (std::size_t i = 0; i < ref.rgb.size(); ++i) rgb_err = std::max(rgb_err, std::abs(out.rgb[i] - ref.rgb[i]));
  for (std::size_t i = 0; i < ref.alpha.size(); ++i) {
    alpha_err = std::max(alpha_err, std::abs(out.alpha[i] - ref.alpha[i]));
    // Depth is in world units (~3 here): compare relative to the scene's depth.
    depth_err = std::max(depth_err, std::abs(out.depth[i] - ref.depth[i]) / 3.0);
    alpha_sum += ref.alpha[i];
  }
  EXPECT_LT(rgb_err, kMatchTolerance);
  EXPECT_LT(alpha_err, kMatchTolerance);
  EXPECT_LT(depth_err, kMatchTolerance);
  // The scene must actually cover the image, or the comparison proves nothing.
  EXPECT_GT(alpha_sum / ref.alpha.size(), 0.3);
}

// Splats placed in the camera's frame: each at pixel (px, py) of `view` and depth z, round with
// world-space radius exp(log_scale), opaque-ish, a flat colour.
SplatCloud splats_at_pixels(const View& view, const std::vector<Eigen::Vector3d>& pixel_depth, float log_scale) {
  SplatCloud splats;
  splats.sh_degree = 1;
  splats.resize(pixel_depth.size());
  for (std::size_t i = 0; i < pixel_depth.size(); ++i) {
    const auto& [px, py, z] = std::tuple{pixel_depth[i].x(), pixel_depth[i].y(), pixel_depth[i].z()};
    const Eigen::Vector3d cam((px - view.cx) / view.fx * z, (py - view.cy) / view.fy * z, z);
    const Eigen::Vector3d world = view.rotation.transpose() * (cam - view.translation);
    for (int k = 0; k < 3; ++k) {
      splats.means[3 * i + k] = static_cast<float>(world[k]);
      splats.log_scales[3 * i + k] = log_scale + 0.1f * k;  // slightly elongated: J's x/z terms act
    }
    const float q[4] = {0.9f, 0.2f, -0.3f, 0.1f};
    for (int k = 0; k < 4; ++k) splats.rotations[4 * i + k] = q[k];
    splats.opacity_logits[i] = 1.5f;
    for (std::size_t k = 0; k < 3 * 4; ++k) splats.sh[i * 12 + k] = 0.3f * std::sin(1.7f * (i + 1) * (k + 1));
  }
  return splats;
}

TEST(Rasterize, ALargeSplatCentredOutsideTheImageIsDrawnWhereItReachesIn) {
  // Centred 40% of the width left of the image (the old rule culled means beyond 15%) and also
  // beyond the Jacobian's 1.3x clamp; wide enough to cover the left fifth of the image.
  const View view = test_view(40, 30, 36);
  const SplatCloud splats = splats_at_pixels(view, {{-16, 15, 3}}, 0.0f);
  const ReferenceImage ref = render_reference(splats, view, {});
  RenderOutput out;
  RasterState state;
  render(splats, view, {}, out, state);
  double left = 0, right = 0, err = 0;
  for (int row = 0; row < view.height; ++row) {
    left += ref.alpha[row * view.width + 0];
    right += ref.alpha[row * view.width + view.width - 1];
  }
  EXPECT_GT(left / view.height, 0.2) << "its visible part must be drawn";
  EXPECT_LT(right / view.height, left / view.height);
  for (std::size_t i = 0; i < ref.alpha.size(); ++i) err = std::max(err, std::abs(out.alpha[i] - ref.alpha[i]));
  for (std::size_t i = 0; i < ref.rgb.size(); ++i) err = std::max(err, std::abs(out.rgb[i] - ref.rgb[i]));
  EXPECT_LT(err, kMatchTolerance);
  // A splat whose extent reaches no pixel centre is culled, as before.
  const SplatCloud far = splats_at_pixels(view, {{-400, 15, 3}}, -3.0f);
  render(far, view, {}, out, state);
  for (const float a : out.alpha) EXPECT_EQ(a, 0.f);
}

TEST(Rasterize, TiledMatchesReference) {
  RenderSettings settings;
  settings.background = {0.2f, 0.4f, 0.6f};
  expect_matches_reference(random_splats(scene(400, 7)), test_view(70, 50, 60), settings);
}

TEST(Rasterize, TiledMatchesReferenceOpaqueAndLowDegree) {
  // Opaque, large splats: pixels saturate, so the T < 1e-4 stop and the 0.99 clamp both apply.
  RandomSplatOptions o = scene(300, 11);
  o.opacity_logit_min = 3, o.opacity_logit_max = 8;
  o.log_scale_min = -2, o.log_scale_max = -0.5;
  const SplatCloud splats = random_splats(o);
  RenderSettings settings;
  settings.sh_degree = 1;
  expect_matches_reference(splats, test_view(37, 29, 30), settings);
  RenderOutput out;
  RasterState state;
  render(splats, test_view(37, 29, 30), settings, out, state);
  int saturated = 0;
  for (const float t : state.final_transmittance) saturated += t < 1e-3f;
  EXPECT_GT(saturated, 100);
}

TEST(Rasterize, SameResultForAnyThreadCount) {
  const SplatCloud splats = random_splats(scene(500, 3));
  const View view = test_view(90, 70, 80);
  std::vector<float> v_rgb(3 * 90 * 70), v_alpha(90 * 70);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1, 1);
  for (float& v : v_rgb) v = u(rng);
  for (float& v : v_alpha) v = u(rng);
  auto run = [&](int threads, RenderOutput& out, SplatCloud& grads) {
    ScopedThreads scoped(threads);
    RasterState state;
    render(splats, view, {}, out, state);
    v_render(splats, state, v_rgb, v_alpha, grads);
  };
  RenderOutput a, b;
  SplatCloud ga, gb;
  run(1, a, ga);
  run(3, b, gb);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.alpha, b.alpha);
  // Per-worker buffers are summed in worker order; with 1 vs 3 workers the order differs, so
  // sums may differ in the last bits: compare to float rounding of the summed magnitudes.
  for (std::size_t i = 0; i < ga.means.size(); ++i) EXPECT_NEAR(ga.means[i], gb.means[i], 1e-4 * (1 + std::abs(ga.means[i])));
  // The same thread count twice must be bit-identical.
  SplatCloud gc;
  RenderOutput c;
  run(3, c, gc);
  EXPECT_EQ(gb.means, gc.means);
  EXPECT_EQ(gb.sh, gc.sh);
  EXPECT_EQ(gb.rotations, gc.rotations);
}

// --- Finite differences -------------------------------------------------------------------

struct Loss {
  std::vector<double> w_rgb, w_alpha;
  double operator()(const ReferenceImage& img) const {
    double sum = 0;
    for (std::size_t i = 0; i < img.rgb.size(); ++i) sum += w_rgb[i] * img.rgb[i];
    for (std::size_t i = 0; i < img.alpha.size(); ++i) sum += w_alpha[i] * img.alpha[i];
    return sum;
  }
};

void check_group(const char* name, const std::vector<float>& analytic, std::vector<double>& param,
                 const std::function<double()>& loss) {
  // Central differences in double with a step far below any pixel-scale feature, so no 1/255
  // contour crosses a pixel centre (such a jump would swamp the quotient).
  constexpr double kStep = 1e-6;
  std::vector<double> numeric(param.size());
  double scale = 0;
  for (std::size_t i = 0; i < param.size(); ++i) {
    const double saved = param[i];
    param[i] = saved + kStep;
    const double up = loss();
    param[i] = saved - kStep;
    const double down = loss();
    param[i] = saved;
    numeric[i] = (up - down) / (2 * kStep);
    scale = std::max(scale, std::abs(numeric[i]));
  }
  ASSERT_GT(scale, 0) << name << ": the loss does not depend on this parameter at all";
  ASSERT_EQ(analytic.size(), param.size());
  for (std::size_t i = 0; i < param.size(); ++i) {
    // The analytic side is float: ~1e-7 per operation over tens of layers, amplified where T is
    // recovered by division; 1e-3 relative plus 1e-4 of the group's largest gradient.
    EXPECT_NEAR(analytic[i], numeric[i], 1e-3 * std::abs(numeric[i]) + 1e-4 * scale)
        << name << "[" << i << "]";
  }
}

void check_gradients(const SplatCloud& splats, const View& view, const RenderSettings& settings, std::uint64_t seed) {
  const std::size_t pixels = static_cast<std::size_t>(view.width) * view.height;
  Loss loss;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < 3 * pixels; ++i) loss.w_rgb.push_back(u(rng));
  for (std::size_t i = 0; i < pixels; ++i) loss.w_alpha.push_back(u(rng));
  RenderOutput out;
  RasterState state;
  render(splats, view, settings, out, state);
  const std::vector<float> v_rgb(loss.w_rgb.begin(), loss.w_rgb.end());
  const std::vector<float> v_alpha(loss.w_alpha.begin(), loss.w_alpha.end());
  SplatCloud grads;
  v_render(splats, state, v_rgb, v_alpha, grads);
  SplatCloud64 p = to_double(splats);
  auto f = [&] { return loss(render_reference(p, view, settings)); };
  check_group("means", grads.means, p.means, f);
  check_group("log_scales", grads.log_scales, p.log_scales, f);
  check_group("rotations", grads.rotations, p.rotations, f);
  check_group("opacity_logits", grads.opacity_logits, p.opacity_logits, f);
  check_group("sh", grads.sh, p.sh, f);
}

TEST(RasterizeGradients, MatchFiniteDifferences) {
  RandomSplatOptions o = scene(12, 21);
  o.radius = 0.6;
  o.log_scale_min = -2.2, o.log_scale_max = -1.2;
  o.opacity_logit_min = -1, o.opacity_logit_max = 6;  // includes splats at the 0.99 clamp
  o.dc_range = 1.5;                                    // includes colours clamped at 0
  RenderSettings settings;
  settings.background = {0.3f, 0.1f, 0.7f};
  check_gradients(random_splats(o), test_view(24, 20, 22), settings, 4);
}

TEST(RasterizeGradients, ViewDirectionPathOfTheMean) {
  // Splats too small to move the image much: the mean's gradient then comes mostly through
  // the SH view direction, which this checks in isolation from the coverage path.
  RandomSplatOptions o = scene(6, 33);
  o.radius = 0.5;
  o.log_scale_min = -2.0, o.log_scale_max = -1.5;
  o.dc_range = 0.2, o.rest_range = 1.0;
  check_gradients(random_splats(o), test_view(20, 18, 18), {}, 9);
}

TEST(RasterizeGradients, SplatsBeyondTheJacobianClamp) {
  // Means outside each side of the image, beyond the 1.3x field of view where J is clamped, and
  // one inside for contrast: the clamped branches of the backward pass.
  const View view = test_view(24, 20, 22);
  const SplatCloud splats =
      splats_at_pixels(view, {{-6, 9, 3}, {31, 11, 2.5}, {10, -5, 3.5}, {13, 26, 3}, {12, 10, 4}}, -1.1f);
  RenderSettings settings;
  settings.background = {0.2f, 0.5f, 0.1f};
  check_gradients(splats, view, settings, 17);
}

}  // namespace
}  // namespace hs::splat
