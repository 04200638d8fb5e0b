// The splats training starts from (3DGS sec. 5.1): one isotropic splat per COLMAP point, its
// size the mean distance to its 3 nearest neighbours, opacity 0.1, colour the point's. With
// masks only the points inside every mask that sees them (the visual hull) are kept, and random
// points of the hull, coloured from the first view that sees them, top them up to
// `random_points`. With fewer than `min_points` COLMAP points (a synthetic capture's true
// cameras come without any) only random points: inside the hull with masks, else anywhere in
// the region the cameras look at.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "handsplatter/core/describe.h"
#include "handsplatter/io/splat_ply.h"
#include "handsplatter/splat/dataset.h"

namespace hs::splat {

struct InitOptions {
  std::size_t min_points = 1000;
  std::size_t random_points = 20000;
  int sh_degree = 3;  // storage degree of the result (higher orders zero)
};
HS_DESCRIBE(InitOptions, min_points, random_points, sh_degree)

// The point the training cameras' optical axes pass closest to (least squares), and the radius
// of the region they see around it: the half field of view at that distance.
struct ViewedRegion {
  Eigen::Vector3d centre;
  double radius;
};
ViewedRegion viewed_region(const Dataset& data, const std::vector<std::size_t>& frames);

// 3DGS's scene extent: 1.1 x the largest camera distance from the cameras' mean centre.
double camera_extent(const Dataset& data, const std::vector<std::size_t>& frames);

SplatCloud initial_splats(const Dataset& data, const std::vector<std::size_t>& frames,
                          const InitOptions& options, std::mt19937_64& rng);

}  // namespace hs::splat
