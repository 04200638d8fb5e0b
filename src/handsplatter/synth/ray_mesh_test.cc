#include "handsplatter/synth/ray_mesh.h"

#include <gtest/gtest.h>

#include <random>

namespace hs {
namespace {

// The cube [0, 1]^3 as 12 triangles.
struct Cube {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<std::uint32_t, 3>> f;
  Cube() {
    for (int i = 0; i < 8; ++i) v.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    // Each face by its four corners in order around it.
    const std::array<std::array<std::uint32_t, 4>, 6> quads = {{{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                                                 {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}}};
    for (const auto& q : quads) {
      f.push_back({q[0], q[1], q[2]});
      f.push_back({q[0], q[2], q[3]});
    }
  }
};

// From the centre every ray leaves where the slab bound says: t = min over axes of 0.5 / |d_i|.
TEST(RayMesh, FromInsideTheRayLeavesWhereTheSlabsSay) {
  const Cube cube;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> unit(0, 1);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d d(unit(rng), unit(rng), unit(rng));
    double want = 1e300;
    for (int i = 0; i < 3; ++i) want = std::min(want, 0.5 / std::abs(d[i]));
    const auto t = nearest_hit(cube.v, cube.f, {0.5, 0.5, 0.5}, d);
    ASSERT_TRUE(t) << d.transpose();
    EXPECT_NEAR(*t, want, 1e-9) << d.transpose();
  }
}

TEST(RayMesh, FromOutsideTheNearFaceAndMisses) {
  const Cube cube;
  const auto t = nearest_hit(cube.v, cube.f, {-2, 0.3, 0.6}, {2, 0, 0});  // t counts |direction|s
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 1.0, 1e-12);
  EXPECT_FALSE(nearest_hit(cube.v, cube.f, {-2, 0.3, 0.6}, {-1, 0, 0}));   // pointing away
  EXPECT_FALSE(nearest_hit(cube.v, cube.f, {-2, 1.5, 0.6}, {1, 0, 0}));    // passing beside
  EXPECT_FALSE(nearest_hit(cube.v, {}, {0.5, 0.5, 0.5}, {1, 0, 0}));       // no faces
}

}  // namespace
}  // namespace hs
