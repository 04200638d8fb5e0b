#include "handsplatter/report/overlay.h"

#include <gtest/gtest.h>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

bool near_colour(const cv::Vec3b& p, int r, int g, int b, int tolerance = 60) {
  return std::abs(p[0] - r) <= tolerance && std::abs(p[1] - g) <= tolerance &&
         std::abs(p[2] - b) <= tolerance;
}

// A 400 x 200 view: index MCP (5) and PIP (6) measured along y = 100, the PIP excluded; the
// wrist measured at the left; MediaPipe's wrist landmark at (300, 160); a mask rectangle.
ViewOverlay example() {
  ViewOverlay v;
  v.image_rgb = cv::Mat(200, 400, CV_8UC3, cv::Scalar(0, 0, 0));
  v.mask = cv::Mat(200, 400, CV_8UC1, cv::Scalar(0));
  v.mask(cv::Rect(20, 20, 360, 160)).setTo(255);
  v.joints[0] = Eigen::Vector2d(60.5, 100.5);
  v.joints[5] = Eigen::Vector2d(200.5, 100.5);
  v.joints[6] = Eigen::Vector2d(300.5, 60.5);
  v.excluded[6] = true;
  std::array<Eigen::Vector2d, kNumLandmarks> marks;
  marks.fill(Eigen::Vector2d(300.5, 160.5));
  v.landmarks = marks;
  return v;
}

TEST(Overlay, DrawsMaskSkeletonLandmarksAndExcludedJoints) {
  const cv::Mat out = draw_overlay(example(), 400);
  ASSERT_EQ(out.cols, 400);
  ASSERT_EQ(out.rows, 200);
  EXPECT_TRUE(near_colour(out.at<cv::Vec3b>(100, 130), 40, 220, 40)) << "skeleton wrist-MCP";
  EXPECT_TRUE(near_colour(out.at<cv::Vec3b>(80, 250), 255, 40, 40)) << "bone into an excluded joint";
  EXPECT_TRUE(near_colour(out.at<cv::Vec3b>(160, 300), 255, 220, 0)) << "landmark";
  EXPECT_TRUE(near_colour(out.at<cv::Vec3b>(100, 20), 0, 200, 255)) << "mask outline";
  EXPECT_EQ(out.at<cv::Vec3b>(140, 100), cv::Vec3b(0, 0, 0)) << "nothing drawn away from it all";
}

TEST(Overlay, ScalesDownWithItsCoordinates) {
  const cv::Mat out = draw_overlay(example(), 200);
  ASSERT_EQ(out.cols, 200);
  ASSERT_EQ(out.rows, 100);
  EXPECT_TRUE(near_colour(out.at<cv::Vec3b>(50, 65), 40, 220, 40)) << "skeleton at half scale";
  EXPECT_TRUE(near_colour(out.at<cv::Vec3b>(80, 150), 255, 220, 0)) << "landmark at half scale";
}

TEST(Overlay, CropsToTheHand) {
  ViewOverlay v;
  v.image_rgb = cv::Mat(400, 800, CV_8UC3, cv::Scalar(0, 0, 0));
  v.mask = cv::Mat(400, 800, CV_8UC1, cv::Scalar(0));
  v.mask(cv::Rect(100, 100, 100, 50)).setTo(255);
  std::array<Eigen::Vector2d, kNumLandmarks> marks;
  marks.fill(Eigen::Vector2d(150.5, 125.5));
  v.landmarks = marks;
  const cv::Mat out = draw_overlay(v, 400);
  ASSERT_EQ(out.cols, 140);  // the mask's box, 100 x 50, and a fifth of it on each side
  ASSERT_EQ(out.rows, 70);
  EXPECT_TRUE(near_colour(out.at<cv::Vec3b>(35, 70), 255, 220, 0)) << "landmark, in crop pixels";
}

TEST(Overlay, RefusesAMaskOfAnotherSize) {
  ViewOverlay v = example();
  v.mask = cv::Mat(10, 10, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(draw_overlay(v, 400), Error);
  EXPECT_THROW(draw_overlay(example(), 0), Error);
}

}  // namespace
}  // namespace hs
