// Where a ray first meets a triangle mesh, by brute force over every face (Moller & Trumbore,
// "Fast, minimum storage ray-triangle intersection", 1997): for a few rays against a posed
// hand's mesh, where building an Embree scene (synth/renderer.h) would cost more than the casts.
//
//   std::optional<double> t = nearest_hit(vertices, faces, origin, direction);  // origin + t dir
//
// Faces are counter-clockwise seen from outside (io/mesh_ply.h). By default both sides count;
// kLeaving counts only faces the ray leaves through (its direction along the outward normal):
// from inside one finger, where the posed mesh lets a fingertip sink into the palm or a thumb
// cross a finger, the finger's own skin rather than the palm's or thumb's. Pure; no state.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace hs {

enum class FaceSide { kAny, kLeaving };

// The smallest t > 0 at which origin + t direction lies on a face (of the side asked), or
// nullopt when it meets none. t is in units of |direction|; a ray in a face's plane does not
// hit it.
std::optional<double> nearest_hit(const std::vector<Eigen::Vector3d>& vertices,
                                  const std::vector<std::array<std::uint32_t, 3>>& faces,
                                  const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                  FaceSide side = FaceSide::kAny);

}  // namespace hs
