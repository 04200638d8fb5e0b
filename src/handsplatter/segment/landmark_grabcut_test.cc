#include "handsplatter/segment/landmark_grabcut.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

// An open right hand, palm 100 px long, in a 480x400 image.
std::array<Eigen::Vector2d, 21> open_hand() {
  std::array<Eigen::Vector2d, 21> p;
  p[0] = {240, 340};
  const double mcp_x[4] = {200, 232, 262, 290};
  const double lengths[4] = {95, 105, 95, 75};
  for (int f = 0; f < 4; ++f) {
    const int base = 5 + 4 * f;
    p[base] = {mcp_x[f], 240};
    const Eigen::Vector2d dir = Eigen::Vector2d((mcp_x[f] - 245) * 0.004, -1).normalized();
    for (int b = 1; b <= 3; ++b) p[base + b] = p[base] + dir * lengths[f] * b / 3.0;
  }
  p[1] = {205, 320};
  p[2] = {170, 295};
  p[3] = {148, 270};
  p[4] = {130, 250};
  return p;
}

// The truth: the skeleton drawn 24 px thick plus the palm, in a skin colour on a textured,
// colourful background.
void render(const std::array<Eigen::Vector2d, 21>& p, cv::Mat& image, cv::Mat& truth) {
  std::mt19937 rng(11);
  image.create(400, 480, CV_8UC3);
  cv::randu(image, cv::Scalar(0, 40, 60), cv::Scalar(120, 160, 200));
  cv::GaussianBlur(image, image, cv::Size(0, 0), 2.0);
  truth = cv::Mat(image.size(), CV_8UC1, cv::Scalar(0));
  std::vector<cv::Point> pts;
  for (const auto& l : p) pts.emplace_back(static_cast<int>(l.x()), static_cast<int>(l.y()));
  for (const auto& e : hand_skeleton_edges()) cv::line(truth, pts[e[0]], pts[e[1]], 255, 24);
  std::vector<cv::Point> palm = {pts[0], pts[1], pts[5], pts[9], pts[13], pts[17]}, hull;
  cv::convexHull(palm, hull);
  cv::fillConvexPoly(truth, hull, 255);
  cv::Mat skin(image.size(), CV_8UC3);
  cv::randn(skin, cv::Scalar(215, 165, 140), cv::Scalar(8, 8, 8));
  skin.copyTo(image, truth);
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  return static_cast<double>(cv::countNonZero(a & b)) / cv::countNonZero(a | b);
}

TEST(LandmarkGrabCut, RecoversADrawnHand) {
  const auto landmarks = open_hand();
  cv::Mat image, truth;
  render(landmarks, image, truth);
  // Landmarks a few pixels off, as a detector's are.
  auto noisy = landmarks;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (auto& l : noisy) l += Eigen::Vector2d{noise(rng), noise(rng)};
  const cv::Mat mask = segment_hand(image, noisy, LandmarkGrabCutOptions{});
  ASSERT_EQ(mask.type(), CV_8UC1);
  ASSERT_EQ(mask.size(), image.size());
  const double score = iou(mask, truth);
  EXPECT_GT(score, 0.9) << "IoU " << score;
  RecordProperty("iou", std::to_string(score));
  // The skeleton-only mask (no GrabCut) is a much worse guess: GrabCut is doing the work.
  cv::Mat skeleton(image.size(), CV_8UC1, cv::Scalar(0));
  for (const auto& e : hand_skeleton_edges()) {
    cv::line(skeleton, cv::Point(noisy[e[0]].x(), noisy[e[0]].y()),
             cv::Point(noisy[e[1]].x(), noisy[e[1]].y()), 255, 5);
  }
  EXPECT_LT(iou(skeleton, truth), score - 0.2);
}

TEST(LandmarkGrabCut, SameMaskWhateverRanBeforeOnTheThread) {
  // A background whose colours overlap the skin's, so the colour models' k-means has several
  // near-equal solutions and its seeding decides among them (as on a photo of a wooden table).
  const auto landmarks = open_hand();
  cv::Mat image, truth;
  render(landmarks, image, truth);
  cv::Mat table(image.size(), CV_8UC3);
  cv::randn(table, cv::Scalar(200, 150, 120), cv::Scalar(30, 30, 30));
  table.copyTo(image, ~truth);
  const cv::Mat first = segment_hand(image, landmarks, LandmarkGrabCutOptions{});
  cv::theRNG() = cv::RNG(777);  // as any other OpenCV call on this thread may leave it
  const cv::Mat second = segment_hand(image, landmarks, LandmarkGrabCutOptions{});
  EXPECT_EQ(cv::countNonZero(first != second), 0);
}

TEST(LandmarkGrabCut, RejectsBadInput) {
  cv::Mat image(100, 100, CV_8UC3, cv::Scalar(0));
  std::array<Eigen::Vector2d, 21> collapsed;
  collapsed.fill({50, 50});
  EXPECT_THROW(segment_hand(image, collapsed, LandmarkGrabCutOptions{}), Error);
  EXPECT_THROW(segment_hand(cv::Mat(), open_hand(), LandmarkGrabCutOptions{}), Error);
  LandmarkGrabCutOptions bad;
  bad.probable_width = 0.05;
  EXPECT_THROW(segment_hand(image, open_hand(), bad), UsageError);
}

TEST(LandmarkGrabCut, HandOutsideTheImageGivesAnEmptyMask) {
  cv::Mat image(100, 100, CV_8UC3, cv::Scalar(30, 60, 90));
  auto far = open_hand();
  for (auto& l : far) l += Eigen::Vector2d(5000, 5000);
  EXPECT_EQ(cv::countNonZero(segment_hand(image, far, LandmarkGrabCutOptions{})), 0);
}

}  // namespace
}  // namespace hs
