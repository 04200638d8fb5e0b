// Joints in 3-D from one landmark's 2-D detections in many views.
//
// Two methods (selected in `measure`, compared in the accuracy benchmark):
// - Paper (Chen et al., Methods C): a circle of radius r px around the landmark in each view; the
//   hand points that project inside the circles of at least `min_views` views form the joint
//   region; the joint is their median (component-wise).
// - Robust: RANSAC over pairs of views (every pair, so no randomness: at most a few hundred), a
//   two-view linear triangulation per pair scored by how many views it reprojects within the
//   threshold, then Ceres least squares over the inlier views with a Huber loss, each residual
//   weighted by the landmark's confidence. Independent of the splat cloud.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "handsplatter/core/describe.h"
#include "handsplatter/reconstruct/posed_camera.h"

namespace hs {

struct LandmarkObservation {
  int view = 0;            // index into the views
  Eigen::Vector2d pixel;   // corner-origin pixels in that view's camera
  double confidence = 1;   // (0, 1]: the landmark model's presence score for the view
  // Found by the palm detector in that view. false: recovered (the landmark model run on a crop
  // taken from other views' results), so its error is not independent of theirs.
  bool detected = true;
};

struct TriangulatedPoint {
  bool valid = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::vector<int> views_used;         // views whose detection supports the point
  double mean_reprojection_px = 0;     // over views_used
  std::string failure;                 // why not valid, for QC
};

struct PaperTriangulationOptions {
  double circle_radius_px = 12;
  int min_views = 5;
  void check() const;
};
HS_DESCRIBE(PaperTriangulationOptions, circle_radius_px, min_views)

struct RobustTriangulationOptions {
  double inlier_threshold_px = 10;
  double huber_px = 3;
  int min_inlier_views = 3;
  void check() const;
};
HS_DESCRIBE(RobustTriangulationOptions, inlier_threshold_px, huber_px, min_inlier_views)

TriangulatedPoint triangulate_paper(const std::vector<Eigen::Vector3f>& hand_points,
                                    const std::vector<PosedCamera>& views,
                                    const std::vector<LandmarkObservation>& observations,
                                    const PaperTriangulationOptions& options);

TriangulatedPoint triangulate_robust(const std::vector<PosedCamera>& views,
                                     const std::vector<LandmarkObservation>& observations,
                                     const RobustTriangulationOptions& options);

// Linear (DLT) triangulation from two or more views, in undistorted normalised coordinates;
// nullopt when the rays are (nearly) parallel.
std::optional<Eigen::Vector3d> triangulate_linear(const std::vector<PosedCamera>& views,
                                                  const std::vector<LandmarkObservation>& observations);

// Pixel distance between the observation and the point's projection; +inf behind the camera.
double reprojection_error_px(const PosedCamera& view, const Eigen::Vector3d& point,
                             const Eigen::Vector2d& pixel);

}  // namespace hs
