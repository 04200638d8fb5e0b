#include "handsplatter/reconstruct/triangulate.h"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "handsplatter/core/error.h"
#include "handsplatter/core/numeric.h"
#include "handsplatter/reconstruct/reprojection.h"

namespace hs {

void PaperTriangulationOptions::check() const {
  if (!(circle_radius_px > 0)) throw OptionError("the circle radius must be positive", &circle_radius_px, "PaperTriangulationOptions::circle_radius_px");
  if (min_views < 2) throw OptionError("at least 2 supporting views are needed", &min_views, "PaperTriangulationOptions::min_views");
}

void RobustTriangulationOptions::check() const {
  if (!(inlier_threshold_px > 0)) {
    throw OptionError("the inlier threshold must be positive", &inlier_threshold_px, "RobustTriangulationOptions::inlier_threshold_px");
  }
  if (!(huber_px > 0)) throw OptionError("the Huber scale must be positive", &huber_px, "RobustTriangulationOptions::huber_px");
  if (min_inlier_views < 2) throw OptionError("at least 2 inlier views are needed", &min_inlier_views, "RobustTriangulationOptions::min_inlier_views");
}

double reprojection_error_px(const PosedCamera& view, const Eigen::Vector3d& point,
                             const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d in_cam = view.cam_from_world * point;
  if (in_cam.z() < kMinDepth) return std::numeric_limits<double>::infinity();
  return (view.camera.img_from_cam(in_cam) - pixel).norm();
}

namespace {

void fill_reprojection(const std::vector<PosedCamera>& views,
                       const std::vector<LandmarkObservation>& observations,
                       TriangulatedPoint& result) {
  double sum = 0;
  for (int v : result.views_used) {
    for (const auto& o : observations) {
      if (o.view == v) sum += reprojection_error_px(views[o.view], result.position, o.pixel);
    }
  }
  result.mean_reprojection_px = result.views_used.empty() ? 0 : sum / result.views_used.size();
}

void check_observations(const std::vector<PosedCamera>& views,
                        const std::vector<LandmarkObservation>& observations) {
  for (const auto& o : observations) {
    if (o.view < 0 || o.view >= static_cast<int>(views.size())) {
      throw Error("landmark observation refers to view " + std::to_string(o.view) +
                      ", which does not exist",
                  "triangulation");
    }
  }
}

}  // namespace

std::optional<Eigen::Vector3d> triangulate_linear(
    const std::vector<PosedCamera>& views, const std::vector<LandmarkObservation>& observations) {
  if (observations.size() < 2) return std::nullopt;
  Eigen::MatrixXd a(2 * observations.size(), 4);
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const PosedCamera& view = views[observations[i].view];
    const Eigen::Vector2d n = view.camera.cam_from_img(observations[i].pixel);
    const Eigen::Matrix<double, 3, 4> p = view.cam_from_world.matrix();
    a.row(2 * i) = n.x() * p.row(2) - p.row(0);
    a.row(2 * i + 1) = n.y() * p.row(2) - p.row(1);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::Vector4d x = svd.matrixV().col(3);
  // Rays that (nearly) meet at infinity give a homogeneous w near zero.
  if (std::abs(x[3]) < 1e-12 * x.head<3>().norm()) return std::nullopt;
  return Eigen::Vector3d(x.head<3>() / x[3]);
}

TriangulatedPoint triangulate_paper(const std::vector<Eigen::Vector3f>& hand_points,
                                    const std::vector<PosedCamera>& views,
                                    const std::vector<LandmarkObservation>& observations,
                                    const PaperTriangulationOptions& options) {
  options.check();
  check_observations(views, observations);
  TriangulatedPoint result;
  if (static_cast<int>(observations.size()) < options.min_views) {
    result.failure = "detected in " + std::to_string(observations.size()) + " views, " +
                     std::to_string(options.min_views) + " needed";
    return result;
  }
  const double r2 = options.circle_radius_px * options.circle_radius_px;
  std::vector<double> xs, ys, zs;
  std::vector<int> support_count(views.size(), 0);
  for (const Eigen::Vector3f& pf : hand_points) {
    const Eigen::Vector3d p = pf.cast<double>();
    int supporting = 0;
    for (const auto& o : observations) {
      const auto pixel = project_into_image(views[o.view], p);
      if (pixel && (*pixel - o.pixel).squaredNorm() <= r2) ++supporting;
    }
    if (supporting < options.min_views) continue;
    xs.push_back(p.x());
    ys.push_back(p.y());
    zs.push_back(p.z());
    for (const auto& o : observations) {
      const auto pixel = project_into_image(views[o.view], p);
      if (pixel && (*pixel - o.pixel).squaredNorm() <= r2) ++support_count[o.view];
    }
  }
  if (xs.empty()) {
    result.failure = "no hand point lies within " + std::to_string(options.circle_radius_px) +
                     " px of the landmark in " + std::to_string(options.min_views) + " views";
    return result;
  }
  result.valid = true;
  result.position = {median(xs), median(ys), median(zs)};
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (support_count[v] > 0) result.views_used.push_back(static_cast<int>(v));
  }
  fill_reprojection(views, observations, result);
  return result;
}

TriangulatedPoint triangulate_robust(const std::vector<PosedCamera>& views,
                                     const std::vector<LandmarkObservation>& observations,
                                     const RobustTriangulationOptions& options) {
  options.check();
  check_observations(views, observations);
  TriangulatedPoint result;
  if (static_cast<int>(observations.size()) < options.min_inlier_views) {
    result.failure = "detected in " + std::to_string(observations.size()) + " views, " +
                     std::to_string(options.min_inlier_views) + " needed";
    return result;
  }
  auto inliers_of = [&](const Eigen::Vector3d& point) {
    std::vector<std::size_t> inliers;
    for (std::size_t i = 0; i < observations.size(); ++i) {
      const auto& o = observations[i];
      if (reprojection_error_px(views[o.view], point, o.pixel) <= options.inlier_threshold_px) {
        inliers.push_back(i);
      }
    }
    return inliers;
  };
  auto error_sum = [&](const Eigen::Vector3d& point, const std::vector<std::size_t>& inliers) {
    double sum = 0;
    for (std::size_t i : inliers) {
      sum += reprojection_error_px(views[observations[i].view], point, observations[i].pixel);
    }
    return sum;
  };

  std::vector<std::size_t> best_inliers;
  Eigen::Vector3d best_point = Eigen::Vector3d::Zero();
  double best_error = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < observations.size(); ++i) {
    for (std::size_t j = i + 1; j < observations.size(); ++j) {
      if (observations[i].view == observations[j].view) continue;
      const auto point = triangulate_linear(views, {observations[i], observations[j]});
      if (!point) continue;
      const auto inliers = inliers_of(*point);
      const double error = error_sum(*point, inliers);
      if (inliers.size() > best_inliers.size() ||
          (inliers.size() == best_inliers.size() && error < best_error)) {
        best_inliers = inliers;
        best_point = *point;
        best_error = error;
      }
    }
  }
  if (static_cast<int>(best_inliers.size()) < options.min_inlier_views) {
    result.failure = "views disagree: at most " + std::to_string(best_inliers.size()) +
                     " agree within " + std::to_string(options.inlier_threshold_px) + " px";
    return result;
  }

  // Refine on the inliers, then once more on the inliers of the refined point.
  Eigen::Vector3d point = best_point;
  for (int round = 0; round < 2; ++round) {
    ceres::Problem problem;
    for (std::size_t i : best_inliers) {
      const auto& o = observations[i];
      const PosedCamera& view = views[o.view];
      auto* cost = new ceres::AutoDiffCostFunction<NormalisedReprojection, 2, 3>(
          new NormalisedReprojection(NormalisedReprojection::of(view, o)));
      problem.AddResidualBlock(cost, new ceres::HuberLoss(options.huber_px), point.data());
    }
    ceres::Solver::Options solver;
    solver.max_num_iterations = 50;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    const auto refined_inliers = inliers_of(point);
    if (static_cast<int>(refined_inliers.size()) < options.min_inlier_views) break;
    best_inliers = refined_inliers;
  }
  result.valid = true;
  result.position = point;
  for (std::size_t i : best_inliers) result.views_used.push_back(observations[i].view);
  std::sort(result.views_used.begin(), result.views_used.end());
  result.views_used.erase(std::unique(result.views_used.begin(), result.views_used.end()),
                          result.views_used.end());
  fill_reprojection(views, observations, result);
  return result;
}

}  // namespace hs
