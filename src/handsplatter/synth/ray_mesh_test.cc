#include "handsplatter/synth/ray_mesh.h"

#include <gtest/gtest.h>

#include <random>

#include "handsplatter/synth/test_mesh.h"

namespace hs {
namespace {

// The cube [0, 1]^3 as 12 triangles, counter-clockwise seen from outside.
struct Cube {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<std::uint32_t, 3>> f;
  Cube() { testing::add_box({0, 0, 0}, {1, 1, 1}, v, f); }
};

// From the centre every ray leaves where the slab bound says: t = min over axes of 0.5 / |d_i|;
// that first hit is a face the ray leaves, so kLeaving finds the same.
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
    EXPECT_EQ(t, nearest_hit(cube.v, cube.f, {0.5, 0.5, 0.5}, d, FaceSide::kLeaving));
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
  // Leaving faces only: from outside the near face is entered, so the far one is the hit.
  const auto out = nearest_hit(cube.v, cube.f, {-2, 0.3, 0.6}, {2, 0, 0}, FaceSide::kLeaving);
  ASSERT_TRUE(out);
  EXPECT_NEAR(*out, 1.5, 1e-12);
}

}  // namespace
}  // namespace hs
