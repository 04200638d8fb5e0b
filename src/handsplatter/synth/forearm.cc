#include "handsplatter/synth/forearm.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hs {
namespace {

constexpr int kAround = 64;
constexpr int kRings = 40;
// Where the section reaches the skin's size, and how much smaller it starts (inside the hand).
constexpr double kBlendMm = 20.0;
constexpr double kInset = 0.92;
constexpr double kElbowGrowth = 0.2;
constexpr double kSettleMm = 80.0;    // distance over which the forearm settles on the table
// A sleeve stands off the skin (cloth over a forearm) and ends in a cuff a little wider still.
constexpr double kSleeveLoose = 1.18;
constexpr double kCuffMm = 6.0;

}  // namespace

void append_forearm(HandScene& scene, double length_mm, double sleeve_from_mm) {
  const Eigen::Vector3d wrist = scene.joints[0];
  // The skin's section through the wrist node: hand vertices within a slab across the long axis.
  const double slab = 3.0 * scene.subject_scale;
  double y_min = 1e300, y_max = -1e300, z_min = 1e300, z_max = -1e300;
  for (const auto& v : scene.vertices) {
    if (std::abs(v.x() - wrist.x()) > slab) continue;
    y_min = std::min(y_min, double(v.y()));
    y_max = std::max(y_max, double(v.y()));
    z_min = std::min(z_min, double(v.z()));
    z_max = std::max(z_max, double(v.z()));
  }
  if (y_min > y_max) return;  // no skin at the wrist (cannot happen for the WebXR hand)
  const double half_y = 0.5 * (y_max - y_min), half_z = 0.5 * (z_max - z_min);
  const double centre_y = 0.5 * (y_max + y_min);
  const Eigen::Isometry3d rig_from_world = scene.world_from_rig.inverse();

  // A tube from `from` to `length_mm` proximal of the wrist node, its section `loose` times the
  // forearm's, closed at the elbow end; appended to `vertices` / `faces`.
  auto tube = [&](double from, double loose, std::vector<Eigen::Vector3f>& vertices,
                  std::vector<std::array<std::uint32_t, 3>>& faces, bool with_bind) {
    const auto first = static_cast<std::uint32_t>(vertices.size());
    for (int r = 0; r <= kRings; ++r) {
      const double s = from + (length_mm - from) * r / kRings;  // mm proximal of the wrist node
      double size = s < kBlendMm ? kInset + (1.0 - kInset) * s / kBlendMm
                                 : 1.0 + kElbowGrowth * (s - kBlendMm) / (length_mm - kBlendMm);
      size *= loose;
      const double hy = size * half_y, hz = size * half_z;
      // The ulnar border comes down from the wrist's height to rest on the table.
      const double bottom = z_min * std::max(0.0, 1.0 - s / kSettleMm) + kTableGapMm;
      const double cz = bottom + hz;
      for (int k = 0; k < kAround; ++k) {
        const double phi = 2.0 * std::numbers::pi * k / kAround;
        const Eigen::Vector3d p(wrist.x() - s, centre_y + hy * std::cos(phi), cz + hz * std::sin(phi));
        vertices.push_back(p.cast<float>());
        if (with_bind) scene.bind_positions.push_back((rig_from_world * p).cast<float>());
      }
    }
    const Eigen::Vector3d end(wrist.x() - length_mm, centre_y,
                              kTableGapMm + loose * (1.0 + kElbowGrowth) * half_z);
    const auto cap = static_cast<std::uint32_t>(vertices.size());
    vertices.push_back(end.cast<float>());
    if (with_bind) scene.bind_positions.push_back((rig_from_world * end).cast<float>());

    auto at = [&](int ring, int k) {
      return first + static_cast<std::uint32_t>(ring * kAround + (k % kAround));
    };
    // Outward-facing, counter-clockwise seen from outside: the tube runs along -x and phi turns
    // from +y to +z, so (ring, k) -> (ring, k + 1) -> (ring + 1, k) winds outward.
    for (int r = 0; r < kRings; ++r) {
      for (int k = 0; k < kAround; ++k) {
        faces.push_back({at(r, k), at(r + 1, k), at(r, k + 1)});
        faces.push_back({at(r, k + 1), at(r + 1, k), at(r + 1, k + 1)});
      }
    }
    for (int k = 0; k < kAround; ++k) faces.push_back({at(kRings, k), cap, at(kRings, k + 1)});
    return first;
  };
  tube(0.0, 1.0, scene.vertices, scene.faces, true);
  if (sleeve_from_mm >= 0) {
    const std::uint32_t first = tube(sleeve_from_mm, kSleeveLoose, scene.sleeve_vertices,
                                     scene.sleeve_faces, false);
    // The cuff: the sleeve's open end turned a few mm outward, so its edge shows.
    const auto cuff = static_cast<std::uint32_t>(scene.sleeve_vertices.size());
    Eigen::Vector3f axis = Eigen::Vector3f::Zero();
    for (int k = 0; k < kAround; ++k) axis += scene.sleeve_vertices[first + k] / kAround;
    for (int k = 0; k < kAround; ++k) {
      const Eigen::Vector3f p = scene.sleeve_vertices[first + k];
      Eigen::Vector3f out = p - axis;
      out.x() = 0;
      const float r = out.norm();
      Eigen::Vector3f q = p + (r > 0 ? out / r : out) * static_cast<float>(0.25 * kCuffMm);
      q.x() += static_cast<float>(kCuffMm);
      scene.sleeve_vertices.push_back(q);
    }
    for (int k = 0; k < kAround; ++k) {
      const std::uint32_t a = first + k, b = first + (k + 1) % kAround;
      const std::uint32_t c = cuff + k, d = cuff + (k + 1) % kAround;
      scene.sleeve_faces.push_back({a, b, c});
      scene.sleeve_faces.push_back({b, d, c});
    }
  }
}

}  // namespace hs
