// The report's interactive 3-D view of the measured hand: the default method's 21 joints and
// bones, each measured joint labelled with its angle (and its 95% interval when the method gives
// one), inside the carved hand cloud (when the run made one) as coloured points, or on request (a
// tick box) the hand's own splats drawn as Gaussians by @mkkellogg/gaussian-splats-3d. The points
// are the first view: they show the hand's shape more clearly than the soft, partly transparent
// splats a CPU training leaves. Drag to turn it, wheel to zoom, double-click to return. No label
// covers another: one that would is moved down past it, with a line back to its joint.
//
//   out << hand_view_section(result, cloud);
//
// Drawn by three.js (assets/three.min.js) and gaussian-splats-3d
// (assets/gaussian-splats-3d.umd.cjs), the pinned npm packages, inlined with the data, so the
// page stays one file that opens offline. The splats are thinned to at most kMaxViewSplats and
// the points to kMaxViewPoints (every k-th, deterministic), so the page opens at once on an
// ordinary laptop. Without the joints in `result` the section is left out; without the scripts
// it says so instead of drawing.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "handsplatter/report/measure_result.h"

namespace hs {

// One Gaussian of the hand: linear scales, a w-first rotation, colour and opacity.
struct ReportSplat {
  Eigen::Vector3f position;
  Eigen::Vector3f scale;
  Eigen::Vector4f rotation;
  std::array<std::uint8_t, 4> rgba;
};

// In the result's world frame (the COLMAP model's).
struct ReportCloud {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<std::array<std::uint8_t, 3>> rgb;  // empty: drawn grey
  std::vector<ReportSplat> splats;               // the carved splats; empty: the points are drawn
};

inline constexpr std::size_t kMaxViewPoints = 6000;
inline constexpr std::size_t kMaxViewSplats = 15000;

std::string hand_view_section(const MeasureResult& result, const ReportCloud& cloud);

}  // namespace hs
