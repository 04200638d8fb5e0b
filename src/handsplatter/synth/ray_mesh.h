// Where a ray first meets a triangle mesh, by brute force over every face (Moller & Trumbore,
// "Fast, minimum storage ray-triangle intersection", 1997): for a few rays against a posed
// hand's mesh, where building an Embree scene (synth/renderer.h) would cost more than the casts.
//
//   std::optional<double> t = nearest_hit(vertices, faces, origin, direction);  // origin + t dir
//
// Both faces' sides count (a ray from inside the hand leaves through its skin). Pure; no state.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace hs {

// The smallest t > 0 at which origin + t direction lies on a face, or nullopt when it meets
// none. t is in units of |direction|; a ray in a face's plane does not hit it.
std::optional<double> nearest_hit(const std::vector<Eigen::Vector3d>& vertices,
                                  const std::vector<std::array<std::uint32_t, 3>>& faces,
                                  const Eigen::Vector3d& origin, const Eigen::Vector3d& direction);

}  // namespace hs
