// The report's interactive 3-D view of the measured hand: the carved hand cloud (when the run
// made one) as coloured points, the default method's 21 joints and bones, and each measured
// joint labelled with its angle (and its 95% interval when the method gives one). Drag to turn
// it, wheel to zoom, double-click to return to the first view.
//
//   out << hand_view_section(result, cloud);
//
// Drawn by three.js (assets/three.min.js, the pinned npm package) inlined with the data, so the
// page stays one file that opens offline. The cloud is thinned to at most kMaxViewPoints points
// (every k-th, deterministic) so the page opens at once on an ordinary laptop. Without the joints
// in `result` the section is left out; without three.min.js it says so instead of drawing.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hs {

// In the result's world frame (the COLMAP model's).
struct ReportCloud {
  std::vector<Eigen::Vector3f> xyz;
  std::vector<std::array<std::uint8_t, 3>> rgb;  // empty: drawn grey
};

inline constexpr std::size_t kMaxViewPoints = 6000;

std::string hand_view_section(const nlohmann::json& result, const ReportCloud& cloud);

}  // namespace hs
