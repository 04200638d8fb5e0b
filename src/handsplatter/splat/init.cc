#include "handsplatter/splat/init.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>

#include "handsplatter/core/error.h"
#include "handsplatter/splat/sh.h"

namespace hs::splat {
namespace {

constexpr float kInitialOpacity = 0.1f;
// Random init stops after this many tries per wanted point (a mask that sees nothing).
constexpr std::size_t kTriesPerPoint = 200;

struct PointCloudAdaptor {
  const std::vector<Eigen::Vector3f>& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloudAdaptor>,
                                                   PointCloudAdaptor, 3>;

// Pixel of a world point in a frame, or false when behind the camera or outside the image.
bool project(const Frame& f, const Eigen::Vector3f& p, int& col, int& row) {
  const Eigen::Vector3d c = f.view.rotation * p.cast<double>() + f.view.translation;
  if (c.z() <= 0) return false;
  const double u = f.view.fx * c.x() / c.z() + f.view.cx, v = f.view.fy * c.y() / c.z() + f.view.cy;
  if (!(u >= 0 && v >= 0 && u < f.view.width && v < f.view.height)) return false;
  col = static_cast<int>(u), row = static_cast<int>(v);
  return true;
}

// Whether p lies inside the mask of every frame that sees it (true without masks), and its
// colour in the first frame that sees it. False when no frame sees it.
bool in_visual_hull(const Dataset& data, const std::vector<std::size_t>& frames, const Eigen::Vector3f& p,
                    std::array<std::uint8_t, 3>& rgb) {
  bool colored = false;
  for (const std::size_t i : frames) {
    const Frame& f = data.frames[i];
    int col, row;
    if (!project(f, p, col, row)) continue;
    if (!f.mask.empty() && f.mask.at<std::uint8_t>(row, col) == 0) return false;
    if (!colored) {
      const cv::Vec3b& px = f.rgb.at<cv::Vec3b>(row, col);
      rgb = {px[0], px[1], px[2]};
      colored = true;
    }
  }
  return colored;
}

void random_points(const Dataset& data, const std::vector<std::size_t>& frames, std::size_t count,
                   std::mt19937_64& rng, std::vector<Eigen::Vector3f>& points,
                   std::vector<std::array<std::uint8_t, 3>>& colors) {
  const ViewedRegion region = viewed_region(data, frames);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (std::size_t tries = 0; points.size() < count && tries < count * kTriesPerPoint; ++tries) {
    Eigen::Vector3d d{unit(rng), unit(rng), unit(rng)};
    if (d.squaredNorm() > 1) continue;
    const Eigen::Vector3f p = (region.centre + region.radius * d).cast<float>();
    std::array<std::uint8_t, 3> rgb{};
    if (in_visual_hull(data, frames, p, rgb)) points.push_back(p), colors.push_back(rgb);
  }
  if (points.empty()) {
    throw Error("could not place any initial splat: no point of the viewed region is inside the masks",
                data.frames[frames.front()].name);
  }
}

}  // namespace

ViewedRegion viewed_region(const Dataset& data, const std::vector<std::size_t>& frames) {
  // Minimise sum_i |(I - d_i d_i^T)(x - c_i)|^2 over x.
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const std::size_t i : frames) {
    const View& v = data.frames[i].view;
    const Eigen::Vector3d d = v.rotation.transpose().col(2);
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - d * d.transpose();
    a += p;
    b += p * v.centre;
  }
  ViewedRegion region;
  region.centre = a.ldlt().solve(b);
  std::vector<double> half_fields;
  for (const std::size_t i : frames) {
    const View& v = data.frames[i].view;
    const double distance = (region.centre - v.centre).norm();
    half_fields.push_back(distance * 0.5 * std::min(v.width / v.fx, v.height / v.fy));
  }
  std::nth_element(half_fields.begin(), half_fields.begin() + half_fields.size() / 2, half_fields.end());
  region.radius = half_fields[half_fields.size() / 2];
  if (!std::isfinite(region.centre.norm()) || !(region.radius > 0)) {
    throw Error("the cameras do not look at a common region (parallel optical axes?)",
                data.frames[frames.front()].name);
  }
  return region;
}

double camera_extent(const Dataset& data, const std::vector<std::size_t>& frames) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const std::size_t i : frames) mean += data.frames[i].view.centre;
  mean /= static_cast<double>(frames.size());
  double radius = 0;
  for (const std::size_t i : frames) radius = std::max(radius, (data.frames[i].view.centre - mean).norm());
  return 1.1 * radius;
}

SplatCloud initial_splats(const Dataset& data, const std::vector<std::size_t>& frames,
                          const InitOptions& options, std::mt19937_64& rng) {
  // COLMAP points of the whole scene: with masks only those on the hand are wanted.
  std::vector<Eigen::Vector3f> points;
  std::vector<std::array<std::uint8_t, 3>> colors;
  const bool masked = !data.frames[frames.front()].mask.empty();
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    // Points without a colour take the photos' (a caller may pass positions only).
    const bool has_colour = i < data.colors.size();
    std::array<std::uint8_t, 3> seen_rgb{};
    if ((masked || !has_colour) && !in_visual_hull(data, frames, data.points[i], seen_rgb)) continue;
    points.push_back(data.points[i]);
    colors.push_back(has_colour ? data.colors[i] : seen_rgb);
  }
  if (points.size() < options.min_points) points.clear(), colors.clear();
  // A hand has little texture, so SfM leaves few points on it: with masks the visual hull tops
  // them up, or the hand would be drawn by a thousand large splats and carve to a sparse cloud.
  if (points.empty() || masked) random_points(data, frames, options.random_points, rng, points, colors);
  const PointCloudAdaptor adaptor{points};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  SplatCloud s;
  s.sh_degree = options.sh_degree;
  const int k = s.sh_coeffs();
  for (std::size_t i = 0; i < points.size(); ++i) {
    unsigned int idx[4];  // nanoflann 1.4's default index type
    float d2[4];
    const std::size_t found = tree.knnSearch(points[i].data(), 4, idx, d2);
    double sum = 0;
    int n = 0;
    for (std::size_t j = 0; j < found; ++j) {
      if (idx[j] == i) continue;
      sum += std::sqrt(d2[j]), ++n;
    }
    // A lone point (or duplicates) gets a size from the point cloud's spread instead.
    const double spacing = n > 0 && sum > 0 ? sum / n : 1e-3 * camera_extent(data, frames);
    for (int c = 0; c < 3; ++c) {
      s.means.push_back(points[i][c]);
      s.log_scales.push_back(static_cast<float>(std::log(spacing)));
    }
    s.rotations.insert(s.rotations.end(), {1.f, 0.f, 0.f, 0.f});
    s.opacity_logits.push_back(std::log(kInitialOpacity / (1 - kInitialOpacity)));
    for (int c = 0; c < 3; ++c) s.sh.push_back(static_cast<float>((colors[i][c] / 255.0 - 0.5) / kShC0));
    s.sh.insert(s.sh.end(), 3 * (k - 1), 0.f);
  }
  return s;
}

}  // namespace hs::splat
