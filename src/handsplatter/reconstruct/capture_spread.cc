#include "handsplatter/reconstruct/capture_spread.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "handsplatter/core/numeric.h"

namespace hs {

CaptureSpread capture_spread(const std::vector<PosedCamera>& views) {
  CaptureSpread out;
  out.views = static_cast<int>(views.size());
  if (views.empty()) return out;
  std::vector<Eigen::Vector3d> centres, axes;
  for (const PosedCamera& v : views) {
    const Rigid3 world_from_cam = v.cam_from_world.inverse();
    centres.push_back(world_from_cam.translation);
    axes.push_back((world_from_cam.rotation * Eigen::Vector3d::UnitZ()).normalized());
  }
  // Nearest point to every axis: sum of (I - a a^T) (x - c) = 0.
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < views.size(); ++i) {
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - axes[i] * axes[i].transpose();
    a += p;
    b += p * centres[i];
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(a);
  const bool aimed = eigen.eigenvalues().minCoeff() > 1e-6 * eigen.eigenvalues().maxCoeff();
  std::vector<double> distances;
  Eigen::Vector3d scene = Eigen::Vector3d::Zero();
  if (aimed) {
    scene = a.ldlt().solve(b);
    for (const auto& c : centres) distances.push_back((c - scene).norm());
  }
  // Without a scene point, the cameras' spread stands in for their distance to it.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& c : centres) mean += c / static_cast<double>(centres.size());
  if (!aimed) {
    for (const auto& c : centres) distances.push_back((c - mean).norm());
  }
  const double scale = std::max(median(distances), 1e-12);
  std::vector<Eigen::Vector3d> positions;
  for (const auto& c : centres) {
    const bool seen = std::any_of(positions.begin(), positions.end(), [&](const Eigen::Vector3d& q) {
      return (q - c).norm() < kSamePositionShare * scale;
    });
    if (!seen) positions.push_back(c);
  }
  out.positions = static_cast<int>(positions.size());
  if (aimed) {
    for (std::size_t i = 0; i < centres.size(); ++i) {
      for (std::size_t j = i + 1; j < centres.size(); ++j) {
        const Eigen::Vector3d u = centres[i] - scene, v = centres[j] - scene;
        if (u.norm() == 0 || v.norm() == 0) continue;
        const double angle = std::atan2(u.cross(v).norm(), u.dot(v)) * 180 / std::numbers::pi;
        out.arc_deg = std::max(out.arc_deg, angle);
      }
    }
  }
  return out;
}

std::optional<std::string> capture_problem(const CaptureSpread& spread) {
  if (spread.positions >= kLeastPositions && spread.arc_deg >= kLeastArcDeg) return std::nullopt;
  char why[240];
  std::snprintf(why, sizeof why,
                "the %d registered views were taken from %d position%s spanning %.0f degrees "
                "(at least %d positions over %.0f degrees are needed): walk the phone along a "
                "180 degree arc round the hand, a photo every step",
                spread.views, spread.positions, spread.positions == 1 ? "" : "s", spread.arc_deg,
                kLeastPositions, kLeastArcDeg);
  return std::string(why);
}

}  // namespace hs
