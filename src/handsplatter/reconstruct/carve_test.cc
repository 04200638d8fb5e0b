#include "handsplatter/reconstruct/carve.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "handsplatter/core/error.h"
#include "handsplatter/reconstruct/test_scene.h"

namespace hs {
namespace {

constexpr double kBallRadius = 0.2;

// The ball's silhouette: pixels whose ray passes within kBallRadius of the origin.
cv::Mat ball_mask(const PosedCamera& view) {
  cv::Mat mask(view.camera.height, view.camera.width, CV_8UC1, cv::Scalar(0));
  const Eigen::Vector3d centre_in_cam = view.cam_from_world * Eigen::Vector3d::Zero();
  for (int r = 0; r < mask.rows; ++r) {
    for (int c = 0; c < mask.cols; ++c) {
      const Eigen::Vector2d n = view.camera.cam_from_img({c + 0.5, r + 0.5});
      const Eigen::Vector3d ray = Eigen::Vector3d(n.x(), n.y(), 1).normalized();
      const double along = centre_in_cam.dot(ray);
      if ((centre_in_cam - along * ray).norm() < kBallRadius) mask.at<uchar>(r, c) = 255;
    }
  }
  return mask;
}

struct Scene {
  std::vector<PosedCamera> views = testing::ring_of_cameras(8, 2.0);
  std::vector<cv::Mat> masks;
  std::vector<Eigen::Vector3f> points;
  std::size_t ball_points = 0;
  Scene() {
    for (const auto& v : views) masks.push_back(ball_mask(v));
    std::mt19937 rng(7);
    std::normal_distribution<float> gauss;
    for (int i = 0; i < 500; ++i) {  // on the ball, slightly inside
      Eigen::Vector3f p{gauss(rng), gauss(rng), gauss(rng)};
      points.push_back(p.normalized() * static_cast<float>(kBallRadius * 0.95));
    }
    ball_points = points.size();
    std::uniform_real_distribution<float> table(-1.0f, 1.0f);
    for (int i = 0; i < 500; ++i) {  // a "table" below the ball, outside every silhouette
      const Eigen::Vector3f p{table(rng), table(rng), -0.5f};
      if (p.head<2>().norm() > 0.45f) points.push_back(p);
    }
  }
};

TEST(Carve, PaperRuleKeepsTheBallAndDropsTheTable) {
  const Scene scene;
  const auto kept = carve_points(scene.points, {}, scene.views, scene.masks, CarveOptions{});
  ASSERT_EQ(kept.size(), scene.ball_points);
  for (std::size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(kept[i], i);
}

TEST(Carve, RobustFractionSurvivesOneBadMask) {
  Scene scene;
  scene.masks[3].setTo(0);  // a failed segmentation in one view
  const auto strict = carve_points(scene.points, {}, scene.views, scene.masks, CarveOptions{});
  CarveOptions robust;
  robust.min_inside_fraction = 0.8;
  const auto tolerant = carve_points(scene.points, {}, scene.views, scene.masks, robust);
  // Every ball point is seen by view 3 (all cameras see the whole ball), so the paper's rule loses
  // them all; 7 of 8 views still vouch for each.
  EXPECT_EQ(strict.size(), 0u);
  EXPECT_EQ(tolerant.size(), scene.ball_points);
}

TEST(Carve, OpacityFloorAndChecks) {
  const Scene scene;
  std::vector<float> opacity(scene.points.size(), 0.9f);
  opacity[0] = 0.1f;
  CarveOptions options;
  options.min_opacity = 0.5;
  const auto kept = carve_points(scene.points, opacity, scene.views, scene.masks, options);
  EXPECT_EQ(kept.size(), scene.ball_points - 1);
  EXPECT_EQ(kept.front(), 1u);
  options.min_inside_fraction = 0;
  EXPECT_THROW(carve_points(scene.points, opacity, scene.views, scene.masks, options), UsageError);
  // A bad value names the member, by name and by address (which the CLI turns into its flag).
  try {
    options.check();
    ADD_FAILURE() << "no error";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &options.min_inside_fraction);
    EXPECT_EQ(e.where(), "CarveOptions::min_inside_fraction");
  }
  std::vector<cv::Mat> wrong_size(scene.masks.size(), cv::Mat(10, 10, CV_8UC1));
  EXPECT_THROW(carve_points(scene.points, {}, scene.views, wrong_size, CarveOptions{}), Error);
}

TEST(PosedCamera, ProjectIntoImageRejectsBehindAndOutside) {
  const auto views = testing::ring_of_cameras(1, 2.0, 0.0);
  EXPECT_TRUE(project_into_image(views[0], {0, 0, 0}).has_value());
  EXPECT_FALSE(project_into_image(views[0], {4, 0, 0}).has_value());  // behind the camera
  EXPECT_FALSE(project_into_image(views[0], {0, 5, 0}).has_value());  // far off to the side
}

}  // namespace
}  // namespace hs
