// Carving the splat cloud down to the hand with the views' hand masks (paper, Methods B).
//
// A point is kept when its projection falls inside the hand mask in every view that sees it (the
// paper's rule, min_inside_fraction = 1), or in at least that fraction of them (the robust
// variant: one bad mask no longer deletes a whole finger). "Sees it" means the point projects
// in front of the camera and inside the image; occlusion is not tested, as in the paper, since
// a hand point hidden behind the hand still projects onto the hand's silhouette.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "handsplatter/core/describe.h"
#include "handsplatter/reconstruct/posed_camera.h"

namespace hs {

struct CarveOptions {
  double min_inside_fraction = 1.0;  // (0, 1]
  int min_views = 2;                 // a point seen by fewer views is dropped: nothing vouches for it
  double min_opacity = 0.0;          // opacity floor in [0, 1); 0 keeps every splat
  void check() const;                // hs::UsageError for out-of-range values
};
HS_DESCRIBE(CarveOptions, min_inside_fraction, min_views, min_opacity)

// masks[k]: CV_8UC1, non-zero = hand, the size of views[k].camera. opacities: one per point in
// [0, 1], or empty when there is no opacity (a plain point cloud). Returns the indices kept, in
// increasing order. Runs in parallel over points.
std::vector<std::size_t> carve_points(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<float>& opacities,
                                      const std::vector<PosedCamera>& views,
                                      const std::vector<cv::Mat>& masks,
                                      const CarveOptions& options);

}  // namespace hs
