#include "handsplatter/synth/ray_mesh.h"

#include <cmath>

namespace hs {

std::optional<double> nearest_hit(const std::vector<Eigen::Vector3d>& vertices,
                                  const std::vector<std::array<std::uint32_t, 3>>& faces,
                                  const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                  FaceSide side) {
  std::optional<double> best;
  for (const auto& f : faces) {
    const Eigen::Vector3d e1 = vertices[f[1]] - vertices[f[0]], e2 = vertices[f[2]] - vertices[f[0]];
    const Eigen::Vector3d p = direction.cross(e2);
    const double det = e1.dot(p);
    // det = -direction . (e1 x e2), and e1 x e2 is the outward normal: det < 0 leaves.
    if (std::abs(det) < 1e-12 || (side == FaceSide::kLeaving && det > 0)) continue;
    const Eigen::Vector3d s = origin - vertices[f[0]];
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double w = direction.dot(q) / det;
    if (w < 0 || u + w > 1) continue;
    const double t = e2.dot(q) / det;
    if (t > 0 && (!best || t < *best)) best = t;
  }
  return best;
}

}  // namespace hs
