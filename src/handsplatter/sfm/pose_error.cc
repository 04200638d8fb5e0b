#include "handsplatter/sfm/pose_error.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <numbers>

#include "handsplatter/core/error.h"
#include "handsplatter/core/numeric.h"

namespace hs {

namespace {

std::string stem(const std::string& name) { return std::filesystem::path(name).replace_extension().string(); }

}  // namespace

PoseErrorReport compare_poses(const ColmapModel& found, const ColmapModel& truth) {
  std::map<std::string, const ColmapImage*> truth_by_stem;
  for (const auto& [id, image] : truth.images) truth_by_stem[stem(image.name)] = &image;
  std::vector<std::pair<const ColmapImage*, const ColmapImage*>> pairs;
  std::set<std::string> seen;
  for (const auto& [id, image] : found.images) {
    const auto it = truth_by_stem.find(stem(image.name));
    if (it == truth_by_stem.end()) continue;
    pairs.emplace_back(&image, it->second);
    seen.insert(it->first);
  }
  if (pairs.size() < 3) {
    throw Error("only " + std::to_string(pairs.size()) +
                    " views are in both models; comparing poses needs at least 3",
                "pose comparison");
  }
  const Eigen::Index n = static_cast<Eigen::Index>(pairs.size());
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    src.col(i) = camera_centre(pairs[i].first->cam_from_world);
    dst.col(i) = camera_centre(pairs[i].second->cam_from_world);
  }
  // Umeyama's solution is unique only when the centres span a plane.
  const Eigen::Matrix3Xd centred = dst.colwise() - dst.rowwise().mean();
  const Eigen::Vector3d spread = Eigen::JacobiSVD<Eigen::Matrix3Xd>(centred).singularValues();
  if (!(spread(1) > 1e-9 * std::max(spread(0), 1e-300))) {
    throw Error("the truth's camera centres are collinear; the alignment is undetermined",
                "pose comparison");
  }
  const Eigen::Matrix4d sim = Eigen::umeyama(src, dst, true);
  const Eigen::Matrix3d sR = sim.topLeftCorner<3, 3>();
  const double scale = std::cbrt(sR.determinant());
  const Eigen::Matrix3d truth_from_found = sR / scale;

  PoseErrorReport report;
  report.scale = scale;
  std::vector<double> centre_errors, rotation_errors;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d aligned = sR * src.col(i) + sim.topRightCorner<3, 1>();
    // A camera of the found model, seen in the truth's frame: cam_from_truth = R_cam * R_sim^T.
    const Eigen::Matrix3d cam_from_truth =
        pairs[i].first->cam_from_world.rotation.toRotationMatrix() * truth_from_found.transpose();
    const Eigen::Matrix3d residual =
        pairs[i].second->cam_from_world.rotation.toRotationMatrix() * cam_from_truth.transpose();
    const double angle = Eigen::AngleAxisd(residual).angle() * 180.0 / std::numbers::pi;
    ViewPoseError view{pairs[i].first->name, (aligned - dst.col(i)).norm(), angle};
    centre_errors.push_back(view.centre_error);
    rotation_errors.push_back(view.rotation_deg);
    report.views.push_back(std::move(view));
  }
  for (const auto& [s, image] : truth_by_stem) {
    if (!seen.count(s)) report.missing.push_back(image->name);
  }
  report.median_centre_error = median(centre_errors);
  report.max_centre_error = *std::max_element(centre_errors.begin(), centre_errors.end());
  report.median_rotation_deg = median(rotation_errors);
  report.max_rotation_deg = *std::max_element(rotation_errors.begin(), rotation_errors.end());
  return report;
}

}  // namespace hs
