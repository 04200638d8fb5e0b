// For tests of code that casts rays on meshes (synth/ray_mesh.h and its users): boxes whose
// answers are known by hand.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace hs::testing {

// The box [lo, hi] appended to a mesh as 12 triangles, counter-clockwise seen from outside (the
// orientation io/mesh_ply.h states for every mesh).
inline void add_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::vector<Eigen::Vector3d>& v,
                    std::vector<std::array<std::uint32_t, 3>>& f) {
  const auto base = static_cast<std::uint32_t>(v.size());
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const Eigen::Vector3d centre = (lo + hi) / 2;
  // Each side by its four corners in order around it, then turned to face outwards.
  for (const auto& q : std::vector<std::array<std::uint32_t, 4>>{{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                                                  {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}}) {
    for (std::array<std::uint32_t, 3> t : {std::array{q[0], q[1], q[2]}, std::array{q[0], q[2], q[3]}}) {
      for (auto& i : t) i += base;
      if ((v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).dot(v[t[0]] - centre) < 0) std::swap(t[1], t[2]);
      f.push_back(t);
    }
  }
}

}  // namespace hs::testing
