#include "handsplatter/handfit/hand_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

#include "handsplatter/core/error.h"
#include "handsplatter/handfit/shared_error.h"
#include "handsplatter/handfit/silhouette.h"
#include "handsplatter/handfit/test_hand.h"

namespace hs::handfit {
namespace {

using Observations = std::array<std::vector<LandmarkObservation>, 21>;
using Start = std::array<std::optional<Eigen::Vector3d>, 21>;

// The model's landmarks projected into every view, with Gaussian pixel noise.
Observations project(const std::vector<PosedCamera>& views, const HandParameters& truth,
                     double noise_px, std::mt19937& rng) {
  std::normal_distribution<double> noise(0, noise_px);
  const auto landmarks = predicted_landmarks(truth, Handedness::kRight);
  Observations out;
  for (int v = 0; v < static_cast<int>(views.size()); ++v) {
    for (int l = 0; l < 21; ++l) {
      Eigen::Vector2d pixel = views[v].camera.img_from_cam(views[v].cam_from_world * landmarks[l]);
      pixel += Eigen::Vector2d{noise(rng), noise(rng)};
      out[l].push_back({v, pixel, 1.0});
    }
  }
  return out;
}

// The true landmarks moved by up to `spread` mm: what an independent triangulation hands over.
Start perturbed_start(const HandParameters& truth, double spread, std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-spread, spread);
  const auto landmarks = predicted_landmarks(truth, Handedness::kRight);
  Start start;
  for (int l = 0; l < 21; ++l) start[l] = landmarks[l] + Eigen::Vector3d{d(rng), d(rng), d(rng)};
  return start;
}

double true_angle(const HandParameters& truth, JointId joint) {
  return *joint_angle_deg(joint_centres(truth, Handedness::kRight), joint, AngleDefinition::kAnatomical,
                          Handedness::kRight);
}

double worst_error(const HandFitResult& fit, const HandParameters& truth) {
  double worst = 0;
  for (const JointId& j : measured_joints()) {
    const auto i = fit.interval(j, AngleDefinition::kAnatomical);
    EXPECT_TRUE(i.has_value());
    if (i) worst = std::max(worst, std::abs(i->angle_deg - true_angle(truth, j)));
  }
  return worst;
}

TEST(HandFit, RecoversExactlyProjectedJoints) {
  const auto views = testing::arc_of_cameras(16);
  const HandParameters truth = testing::test_hand(40, 55, 30, 20, 25);
  std::mt19937 rng(1);
  const auto obs = project(views, truth, 0, rng);
  const HandFitOptions options;
  const auto fit = fit_hand(views, obs, {}, {}, perturbed_start(truth, 4, rng), Handedness::kRight, options);
  ASSERT_TRUE(fit.fitted) << fit.failure;
  EXPECT_LT(worst_error(fit, truth), 0.05);
  for (int l = 0; l < 21; ++l) {
    EXPECT_LT((fit.joints[l] - joint_centres(truth, Handedness::kRight)[l]).norm(), 0.05) << l;
  }
  EXPECT_EQ(fit.observations, 16 * 21);
  EXPECT_EQ(fit.outliers, 0);
}

TEST(HandFit, APalmFittedIntoALineIsAFailureNotAnAngle) {
  // Issue 33's fist: landmarks that put the small MCP on the wrist-index line leave the palm's
  // normal, and every finger's hinge with it, undefined; the fit must say so, not give angles
  // (there: 14 "ok" joints with zero-wide intervals, errors up to 99 degrees).
  const auto views = testing::arc_of_cameras(16);
  HandParameters truth = testing::test_hand(40, 55, 30, 20, 25);
  const Eigen::Vector3d w = palm_point(truth.palm.data(), kWrist);
  const Eigen::Vector3d index = palm_point(truth.palm.data(), kIndexMcp);
  for (int point : {kRingMcp, kSmallMcp}) {
    const double t = point == kRingMcp ? 0.96 : 0.9;
    const Eigen::Vector3d on_line = w + t * (index - w) + Eigen::Vector3d(0, 0, point == kRingMcp ? -3 : -6);
    for (int c = 0; c < 3; ++c) truth.palm[3 * point + c] = on_line[c];
  }
  std::mt19937 rng(4);
  const auto fit = fit_hand(views, project(views, truth, 0.5, rng), {}, {}, perturbed_start(truth, 2, rng),
                            Handedness::kRight, {});
  EXPECT_FALSE(fit.fitted);
  EXPECT_NE(fit.failure.find("the fitted palm is degenerate"), std::string::npos) << fit.failure;
}

TEST(HandFit, AJointOnlyRecoveredViewsSeeIsNotDeterminedAndNeverZeroWide) {
  // The index tip seen only in recovered views (detected false): they move the fit, but nothing
  // the palm detector found pins the DIP, so its angle is not known, not known exactly.
  const auto views = testing::arc_of_cameras(16);
  const HandParameters truth = testing::test_hand(30, 45, 20, 15, 20);
  std::mt19937 rng(6);
  Observations obs = project(views, truth, 0.5, rng);
  for (auto& o : obs[8]) o.detected = false;
  const auto fit = fit_hand(views, obs, {}, {}, perturbed_start(truth, 2, rng), Handedness::kRight, {});
  ASSERT_TRUE(fit.fitted) << fit.failure;
  const auto dip = fit.interval({Finger::kIndex, Joint::kDIP}, AngleDefinition::kAnatomical);
  ASSERT_TRUE(dip.has_value());
  EXPECT_EQ(dip->verdict, Verdict::kFailed);
  EXPECT_EQ(dip->why, "not determined by the views (the fit's covariance leaves it free)");
  EXPECT_LT(std::abs(dip->angle_deg - true_angle(truth, {Finger::kIndex, Joint::kDIP})), 1.0);
  // Every other joint keeps a real interval.
  for (const JointId& j : measured_joints()) {
    const auto i = fit.interval(j, AngleDefinition::kAnatomical);
    ASSERT_TRUE(i.has_value());
    if (j == JointId{Finger::kIndex, Joint::kDIP}) continue;
    EXPECT_NE(i->verdict, Verdict::kFailed) << finger_name(j.finger) << " " << joint_name(j.joint) << ": " << i->why;
    EXPECT_GT(i->high_deg - i->low_deg, 0.05);
  }
}

TEST(HandFit, NoisyViewsAndOutlierViewsDoNotPullTheHand) {
  const auto views = testing::arc_of_cameras(20);
  const HandParameters truth = testing::test_hand(30, 70, 40, 15, 35);
  std::mt19937 rng(2);
  Observations obs = project(views, truth, 1.5, rng);
  // Two views swap the ring and small fingers, a third puts the index tip 80 px off.
  for (int v : {4, 13}) {
    for (int k = 0; k < 4; ++k) std::swap(obs[13 + k][v].pixel, obs[17 + k][v].pixel);
  }
  obs[8][9].pixel += Eigen::Vector2d(80, -30);
  const HandFitOptions options;
  const auto fit = fit_hand(views, obs, {}, {}, perturbed_start(truth, 5, rng), Handedness::kRight, options);
  ASSERT_TRUE(fit.fitted) << fit.failure;
  EXPECT_LT(worst_error(fit, truth), 3.0);
  EXPECT_GE(fit.outliers, 9);  // the swapped points (a few swaps land near their partners)
}

TEST(HandFit, IntervalsCoverTheTruthAtTheirLevel) {
  // Independent pixel noise alone: the views' scatter (no shared error) should hold about 95%
  // of the true angles.
  const auto views = testing::arc_of_cameras(16);
  const HandParameters truth = testing::test_hand(25, 45, 20, 15, 20);
  std::mt19937 rng(3);
  HandFitOptions options;
  options.shared_error = false;
  int inside = 0, total = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const auto fit = fit_hand(views, project(views, truth, 2.0, rng), {}, {}, perturbed_start(truth, 3, rng),
                              Handedness::kRight, options);
    ASSERT_TRUE(fit.fitted);
    for (const JointId& j : measured_joints()) {
      const auto i = fit.interval(j, AngleDefinition::kAnatomical);
      ASSERT_TRUE(i);
      const double t = true_angle(truth, j);
      inside += i->low_deg <= t && t <= i->high_deg;
      ++total;
    }
  }
  const double coverage = static_cast<double>(inside) / total;
  EXPECT_GT(coverage, 0.88);
  EXPECT_LT(coverage, 0.995);
}

// Every view's landmarks moved by the same offsets, drawn from the covariance shared_error.h
// gives (the kinds, their frames and correlations, each finger's true curl), then projected with
// pixel noise: the error no residual shows.
Observations project_with_shared_offsets(const std::vector<PosedCamera>& views,
                                         const HandParameters& truth, double noise_px,
                                         std::mt19937& rng) {
  const auto joints = joint_centres(truth, Handedness::kRight);
  std::array<double, 5> curl{};
  for (const JointId& j : measured_joints()) curl[static_cast<int>(j.finger)] += true_angle(truth, j);
  // A square root of the covariance through its eigen-decomposition (it may be singular).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(shared_error_covariance(joints, curl));
  const Eigen::MatrixXd root = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  std::normal_distribution<double> unit(0, 1), noise(0, noise_px);
  Eigen::VectorXd z(63);
  for (int i = 0; i < 63; ++i) z[i] = unit(rng);
  const Eigen::VectorXd offsets = root * z;
  auto landmarks = predicted_landmarks(truth, Handedness::kRight);
  for (int l = 0; l < 21; ++l) landmarks[l] += offsets.segment<3>(3 * l);
  Observations out;
  for (int v = 0; v < static_cast<int>(views.size()); ++v) {
    for (int l = 0; l < 21; ++l) {
      const Eigen::Vector2d pixel = views[v].camera.img_from_cam(views[v].cam_from_world * landmarks[l]);
      out[l].push_back({v, pixel + Eigen::Vector2d{noise(rng), noise(rng)}, 1.0});
    }
  }
  return out;
}

TEST(HandFit, IntervalsCarryTheErrorEveryViewShares) {
  // Offsets of known size shared by all 16 views: the views' scatter alone misses most of them;
  // with the shared error the 95% intervals hold about 95% of the true angles. A resting and a
  // curled hand, so that every curl class of shared_error.h takes part.
  const auto views = testing::arc_of_cameras(16);
  std::mt19937 rng(5);
  HandFitOptions shared, scatter;
  scatter.shared_error = false;
  int inside = 0, inside_scatter = 0, total = 0;
  for (const HandParameters& truth :
       {testing::test_hand(25, 45, 20, 15, 20), testing::test_hand(70, 90, 50, 30, 40)}) {
    for (int trial = 0; trial < 12; ++trial) {
      const Observations obs = project_with_shared_offsets(views, truth, 1.5, rng);
      const Start start = perturbed_start(truth, 3, rng);
      const auto fit = fit_hand(views, obs, {}, {}, start, Handedness::kRight, shared);
      const auto fit_scatter = fit_hand(views, obs, {}, {}, start, Handedness::kRight, scatter);
      ASSERT_TRUE(fit.fitted && fit_scatter.fitted) << fit.failure;
      for (const JointId& j : measured_joints()) {
        for (AngleDefinition d : {AngleDefinition::kAnatomical, AngleDefinition::kPaper}) {
          const auto i = fit.interval(j, d), k = fit_scatter.interval(j, d);
          ASSERT_TRUE(i && k);
          // The same fit, and never narrower than the views' scatter alone.
          EXPECT_DOUBLE_EQ(i->angle_deg, k->angle_deg);
          EXPECT_DOUBLE_EQ(i->sd_views_deg, k->sd_views_deg);
          EXPECT_GT(i->sd_shared_deg, 0);
          EXPECT_EQ(k->sd_shared_deg, 0);
          EXPECT_GE(i->high_deg - i->low_deg, k->high_deg - k->low_deg);
          if (d != AngleDefinition::kAnatomical) continue;
          const double t = true_angle(truth, j);
          inside += i->low_deg <= t && t <= i->high_deg;
          inside_scatter += k->low_deg <= t && t <= k->high_deg;
          ++total;
        }
      }
    }
  }
  const double coverage = static_cast<double>(inside) / total;
  const double coverage_scatter = static_cast<double>(inside_scatter) / total;
  std::printf("coverage over %d angles: %.3f with the shared error, %.3f with the views' scatter alone\n",
              total, coverage, coverage_scatter);
  EXPECT_GT(coverage, 0.88);
  EXPECT_LT(coverage, 0.995);
  EXPECT_LT(coverage_scatter, 0.7);
}

TEST(HandFit, EstimatesLandmarkOffsetsFromBentFingers) {
  // MediaPipe-like landmarks: PIPs and DIPs 12% of their bone proximal, MCPs 15% distal. On
  // bent fingers the fit that models the offsets reads the angles better than one that does not.
  const auto views = testing::arc_of_cameras(20);
  HandParameters truth = testing::test_hand(45, 75, 45, 25, 40);
  truth.offsets = {0.15, -0.12, -0.12, 0, -0.15};
  std::mt19937 rng(4);
  const auto obs = project(views, truth, 1.0, rng);
  const Start start = perturbed_start(truth, 3, rng);
  HandFitOptions with, without;
  with.estimate_offsets = true;
  const auto a = fit_hand(views, obs, {}, {}, start, Handedness::kRight, with);
  const auto b = fit_hand(views, obs, {}, {}, start, Handedness::kRight, without);
  ASSERT_TRUE(a.fitted && b.fitted);
  double error_with = 0, error_without = 0;
  for (const JointId& j : measured_joints()) {
    error_with += std::abs(a.interval(j, AngleDefinition::kAnatomical)->angle_deg - true_angle(truth, j));
    error_without += std::abs(b.interval(j, AngleDefinition::kAnatomical)->angle_deg - true_angle(truth, j));
  }
  EXPECT_LT(error_with, 0.7 * error_without) << error_with << " vs " << error_without;
  EXPECT_LT(a.parameters.offsets[kOffPip], -0.05);
}

TEST(HandFit, MissingFingerPointsStartStraightAndStillFit) {
  const auto views = testing::arc_of_cameras(16);
  const HandParameters truth = testing::test_hand(20, 30, 15, 10, 15);
  std::mt19937 rng(5);
  Start start = perturbed_start(truth, 3, rng);
  start[15].reset();
  start[16].reset();
  start[4].reset();
  const HandFitOptions options;
  const auto fit = fit_hand(views, project(views, truth, 1.0, rng), {}, {}, start, Handedness::kRight, options);
  ASSERT_TRUE(fit.fitted) << fit.failure;
  EXPECT_LT(worst_error(fit, truth), 2.0);
}

TEST(HandFit, MissingPalmPointIsAFailureThatSaysWhich) {
  const auto views = testing::arc_of_cameras(8);
  const HandParameters truth = testing::test_hand(20, 30, 15, 10, 15);
  std::mt19937 rng(6);
  Start start = perturbed_start(truth, 3, rng);
  start[9].reset();
  const auto fit = fit_hand(views, project(views, truth, 1.0, rng), {}, {}, start, Handedness::kRight, {});
  EXPECT_FALSE(fit.fitted);
  EXPECT_NE(fit.failure.find("middle_mcp"), std::string::npos) << fit.failure;
}

TEST(HandFit, IsDeterministic) {
  const auto views = testing::arc_of_cameras(12);
  const HandParameters truth = testing::test_hand(35, 50, 25, 20, 30);
  std::mt19937 rng(7);
  const auto obs = project(views, truth, 2.0, rng);
  const Start start = perturbed_start(truth, 3, rng);
  const auto a = fit_hand(views, obs, {}, {}, start, Handedness::kRight, {});
  const auto b = fit_hand(views, obs, {}, {}, start, Handedness::kRight, {});
  ASSERT_EQ(a.intervals.size(), b.intervals.size());
  for (std::size_t k = 0; k < a.intervals.size(); ++k) {
    EXPECT_EQ(a.intervals[k].angle_deg, b.intervals[k].angle_deg);
    EXPECT_EQ(a.intervals[k].low_deg, b.intervals[k].low_deg);
  }
}

TEST(HandFit, BadOptionsAndViewsAreErrors) {
  HandFitOptions bad;
  bad.loss_scale_sigmas = 0;
  EXPECT_THROW(bad.check(), UsageError);
  const auto views = testing::arc_of_cameras(4);
  Observations obs;
  obs[0].push_back({7, {1, 1}, 1});
  std::mt19937 rng(8);
  EXPECT_THROW(fit_hand(views, obs, {}, {}, perturbed_start(testing::test_hand(0, 0, 0, 0, 0), 1, rng),
                        Handedness::kRight, {}),
               Error);
}

// Every bone capsule of `p`'s fingers and thumb: visit(finger, bone, proximal end, distal end,
// radius), finger 0 = the thumb (its bone 0 the metacarpal), 1..4 = index..small.
template <typename Visit>
void for_each_capsule(const HandParameters& p, Visit visit) {
  const auto j = joint_centres(p, Handedness::kRight);
  for (int f = 0; f < 5; ++f) {
    const std::array<int, 4> chain = f == 0 ? std::array<int, 4>{1, 2, 3, 4}
                                            : std::array<int, 4>{4 * f + 1, 4 * f + 2, 4 * f + 3, 4 * f + 4};
    for (int b = 0; b < 3; ++b) {
      visit(f, b, j[chain[b]], j[chain[b + 1]], p.radii[f == 0 ? 4 : f - 1] * kBoneTaper[b]);
    }
  }
}

// The true hand's silhouette in a view: every capsule of the model drawn in, the palm's hull.
cv::Mat silhouette(const PosedCamera& view, const HandParameters& p) {
  cv::Mat mask = cv::Mat::zeros(view.camera.height, view.camera.width, CV_8U);
  auto pixel = [&](const Eigen::Vector3d& x, double* depth = nullptr) {
    const Eigen::Vector3d c = view.cam_from_world * x;
    if (depth) *depth = c.z();
    const Eigen::Vector2d q = view.camera.img_from_cam(c);
    return cv::Point(static_cast<int>(q.x()), static_cast<int>(q.y()));
  };
  const auto j = joint_centres(p, Handedness::kRight);
  std::vector<cv::Point> palm;
  for (int l : {0, 1, 2, 5, 9, 13, 17}) palm.push_back(pixel(j[l]));
  std::vector<cv::Point> hull;
  cv::convexHull(palm, hull);
  cv::fillConvexPoly(mask, hull, 255);
  for_each_capsule(p, [&](int, int, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
    double depth;
    const cv::Point pa = pixel(a, &depth);
    const double radius_px = radius * view.camera.fx() / depth;
    cv::line(mask, pa, pixel(b), 255, std::max(1, static_cast<int>(2 * radius_px)));
    cv::circle(mask, pa, static_cast<int>(radius_px), 255, -1);
  });
  return mask;
}

// Points on the true hand's finger capsules (not the thumb's metacarpal, inside the palm), as a
// carved splat cloud of the skin would give.
std::vector<Eigen::Vector3f> capsule_cloud(const HandParameters& p, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3f> cloud;
  for_each_capsule(p, [&](int f, int b, const Eigen::Vector3d& a, const Eigen::Vector3d& end, double radius) {
    if (f == 0 && b == 0) return;
    const Eigen::Vector3d axis = end - a;
    const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.normalized().cross(e1);
    for (int i = 0; i < 150; ++i) {
      const double t = u(rng), angle = 2 * std::numbers::pi * u(rng);
      cloud.push_back((a + t * axis + radius * (std::cos(angle) * e1 + std::sin(angle) * e2)).cast<float>());
    }
  });
  return cloud;
}

// No view finds the index DIP or tip, and the start has that DIP 35 degrees straighter than it
// is: only a surface term can bend it. The thumb is straight: flexed, it lies across the index
// finger in most views and its outline is the thumb's, which no assignment can give the index.
struct HiddenIndexTip {
  std::vector<PosedCamera> views = testing::arc_of_cameras(20);
  HandParameters truth = testing::test_hand(30, 50, 45, 0, 0);
  Observations obs;
  Start start;
  explicit HiddenIndexTip(std::mt19937& rng) {
    for (int f = 0; f < kNumFingers; ++f) truth.radii[f] = 0.22 * truth.fingers[f][kProximal];
    truth.radii[4] = 0.22 * truth.thumb[kThumbProximal];
    obs = project(views, truth, 1.0, rng);
    obs[7].clear();
    obs[8].clear();
    HandParameters straighter = truth;
    straighter.fingers[0][kDipFlexion] -= 35 * std::numbers::pi / 180;
    start = perturbed_start(straighter, 2, rng);
  }
  double dip_error(const HandFitResult& fit) const {
    const JointId dip{Finger::kIndex, Joint::kDIP};
    return std::abs(fit.interval(dip, AngleDefinition::kAnatomical)->angle_deg - true_angle(truth, dip));
  }
};

TEST(HandFit, TheOutlinePlacesAFingerWhoseLandmarksAreMissing) {
  // The masks show the bent finger. Without them nothing moves it.
  std::mt19937 rng(9);
  const HiddenIndexTip scene(rng);
  std::vector<cv::Mat> masks;
  for (const auto& v : scene.views) masks.push_back(silhouette(v, scene.truth));
  HandFitOptions with_masks;
  with_masks.use_masks = true;
  const auto a = fit_hand(scene.views, scene.obs, masks, {}, scene.start, Handedness::kRight, with_masks);
  const auto b = fit_hand(scene.views, scene.obs, masks, {}, scene.start, Handedness::kRight, {});
  ASSERT_TRUE(a.fitted && b.fitted);
  EXPECT_GT(a.outline_points, 20 * 20);
  EXPECT_EQ(b.outline_points, 0);
  EXPECT_GT(scene.dip_error(b), 20);
  EXPECT_LT(scene.dip_error(a), 5) << "without masks: " << scene.dip_error(b);
}

TEST(HandFit, TheCloudPlacesAFingerWhoseLandmarksAreMissing) {
  // As the outline test, with the splat cloud's surface in its place.
  std::mt19937 rng(10);
  const HiddenIndexTip scene(rng);
  const auto cloud = capsule_cloud(scene.truth, rng);
  HandFitOptions with_cloud;
  with_cloud.use_cloud = true;
  const auto a = fit_hand(scene.views, scene.obs, {}, cloud, scene.start, Handedness::kRight, with_cloud);
  const auto b = fit_hand(scene.views, scene.obs, {}, cloud, scene.start, Handedness::kRight, {});
  ASSERT_TRUE(a.fitted && b.fitted);
  EXPECT_GT(a.cloud_points, 1000);
  EXPECT_EQ(b.cloud_points, 0);
  EXPECT_GT(scene.dip_error(b), 20);
  EXPECT_LT(scene.dip_error(a), 5) << "without the cloud: " << scene.dip_error(b);
}

TEST(Silhouette, OutlinePointsFollowTheBoundaryAtTheirSpacing) {
  cv::Mat mask = cv::Mat::zeros(100, 100, CV_8U);
  cv::rectangle(mask, cv::Rect(20, 30, 40, 20), 255, cv::FILLED);  // 40 x 20: perimeter ~116 px
  const auto points = outline_points(mask, 4);
  EXPECT_NEAR(static_cast<double>(points.size()), 116 / 4.0, 2);
  for (const auto& q : points) {
    const bool on_x = std::abs(q.x() - 20.5) < 1e-9 || std::abs(q.x() - 59.5) < 1e-9;
    const bool on_y = std::abs(q.y() - 30.5) < 1e-9 || std::abs(q.y() - 49.5) < 1e-9;
    EXPECT_TRUE(on_x || on_y) << q.transpose();
  }
  EXPECT_TRUE(outline_points(cv::Mat(), 4).empty());
  EXPECT_TRUE(outline_points(cv::Mat::zeros(10, 10, CV_8U), 4).empty());
}

TEST(Silhouette, DistanceToSegment) {
  using V = Eigen::Vector2d;
  double t;
  EXPECT_DOUBLE_EQ(distance_to_segment(V(5, 3), V(0, 0), V(10, 0), &t), 3);
  EXPECT_DOUBLE_EQ(t, 0.5);
  EXPECT_NEAR(distance_to_segment(V(13, 4), V(0, 0), V(10, 0), &t), 5, 1e-9);
  EXPECT_DOUBLE_EQ(t, 1);
  EXPECT_NEAR(distance_to_segment(V(-3, 4), V(0, 0), V(10, 0), &t), 5, 1e-9);
  EXPECT_DOUBLE_EQ(t, 0);
  EXPECT_NEAR(distance_to_segment(V(3, 4), V(0, 0), V(0, 0)), 5, 1e-9);  // a point
}

}  // namespace
}  // namespace hs::handfit
