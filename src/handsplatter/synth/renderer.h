// Ray-traced images of a HandScene (Embree 3): antialiased (stratified jittered samples per
// pixel), a soft key light with ray-traced shadows, a soft environment dome sampled with
// occlusion, wrap-lit skin with a specular lobe, and the hand mask from the same samples.
//
//   Renderer renderer(scene);
//   RenderedView out = renderer.render(view, options);   // out.rgb CV_8UC3 (R, G, B), out.mask
//
// Deterministic: every sample's random numbers are a hash of (seed, view index, pixel, sample),
// so the picture does not depend on the thread count. Threading: render() runs its own
// hs::parallel_for; the object is immutable after construction and safe to share.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "handsplatter/synth/materials.h"
#include "handsplatter/synth/scene.h"

namespace hs {

struct RenderOptions {
  int samples_per_axis = 3;   // samples per pixel = its square
  double noise_sigma = 1.5;   // sensor noise, 8-bit levels at mid grey (0: none)
  double blur_sigma_px = 0.0; // extra Gaussian blur (0: none), e.g. 0.6 for a soft lens
  // The phone's view-to-view drift and mishaps (synth/realism.h); the defaults leave it alone.
  double exposure = 1.0;
  Eigen::Vector3d white_balance = Eigen::Vector3d::Ones();
  double defocus_sigma_px = 0.0;
  double motion_blur_px = 0.0, motion_blur_angle_deg = 0.0;
  // A rolling shutter: the sensor's rows are read one after another while the camera moves, so
  // row r sees from the pose interpolated between these two (rotation slerped, centre lerped) at
  // (r + 0.5) / height; the view's own pose is then only the middle row's. Unset: every row
  // sees from the view's pose (a global shutter, as a still photo).
  struct RollingShutter {
    Rigid3 first_row, last_row;  // cam_from_world
  };
  std::optional<RollingShutter> rolling_shutter;
  int view_index = 0;         // part of the sample seeds
  std::uint64_t seed = 0;
};

struct RenderedView {
  cv::Mat rgb;   // CV_8UC3, R G B
  cv::Mat mask;  // CV_8UC1, 255 where at least half the samples hit the hand
};

struct RayHit {
  double distance = 0;  // mm along the (unit) direction
  bool hand = false;    // the hand (else the table, a sleeve or a prop)
};

class Renderer {
 public:
  explicit Renderer(const HandScene& scene);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  RenderedView render(const View& view, const RenderOptions& options) const;
  // The first surface along a ray, nullopt when it leaves the scene.
  std::optional<RayHit> first_hit(const Eigen::Vector3d& origin,
                                  const Eigen::Vector3d& unit_direction) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hs
