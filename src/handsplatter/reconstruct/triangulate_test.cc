#include "handsplatter/reconstruct/triangulate.h"

#include <gtest/gtest.h>

#include <random>

#include "handsplatter/core/error.h"
#include "handsplatter/reconstruct/test_scene.h"

namespace hs {
namespace {

std::vector<LandmarkObservation> observe(const std::vector<PosedCamera>& views,
                                         const Eigen::Vector3d& point, double noise_px,
                                         unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<LandmarkObservation> observations;
  for (int v = 0; v < static_cast<int>(views.size()); ++v) {
    const auto pixel = project_into_image(views[v], point);
    if (pixel) observations.push_back({v, *pixel + Eigen::Vector2d{noise(rng), noise(rng)}, 0.9});
  }
  return observations;
}

TEST(Triangulate, LinearIsExactWithoutNoise) {
  const auto views = testing::ring_of_cameras(5, 2.0);
  const Eigen::Vector3d truth(0.05, -0.03, 0.02);
  const auto x = triangulate_linear(views, observe(views, truth, 0, 1));
  ASSERT_TRUE(x.has_value());
  EXPECT_LT((*x - truth).norm(), 1e-9);
}

TEST(Triangulate, RobustRejectsOutlierViews) {
  const auto views = testing::ring_of_cameras(12, 2.0);
  const Eigen::Vector3d truth(0.05, -0.03, 0.02);
  auto observations = observe(views, truth, 0.5, 2);
  ASSERT_EQ(observations.size(), 12u);
  observations[2].pixel += Eigen::Vector2d(60, -40);  // MediaPipe put it on the wrong finger
  observations[7].pixel += Eigen::Vector2d(-80, 10);
  const auto result = triangulate_robust(views, observations, RobustTriangulationOptions{});
  ASSERT_TRUE(result.valid) << result.failure;
  // 0.5 px of noise over 10 views 2 m away: the error is a fraction of a millimetre.
  EXPECT_LT((result.position - truth).norm(), 2e-3);
  EXPECT_EQ(result.views_used.size(), 10u);
  EXPECT_EQ(std::count(result.views_used.begin(), result.views_used.end(), 2), 0);
  EXPECT_EQ(std::count(result.views_used.begin(), result.views_used.end(), 7), 0);
  EXPECT_LT(result.mean_reprojection_px, 1.5);
}

TEST(Triangulate, RobustFailsWhenViewsDisagree) {
  const auto views = testing::ring_of_cameras(4, 2.0);
  std::vector<LandmarkObservation> observations;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> anywhere(50, 400);
  for (int v = 0; v < 4; ++v) observations.push_back({v, {anywhere(rng), anywhere(rng)}, 1.0});
  const auto result = triangulate_robust(views, observations, RobustTriangulationOptions{});
  EXPECT_FALSE(result.valid);
  EXPECT_FALSE(result.failure.empty());
}

TEST(Triangulate, PaperMedianOfSupportedHandPoints) {
  const auto views = testing::ring_of_cameras(8, 2.0);
  const Eigen::Vector3d joint(0.02, 0.01, 0.0);
  // A blob of hand points around the joint and another blob elsewhere.
  std::vector<Eigen::Vector3f> cloud;
  std::mt19937 rng(4);
  std::normal_distribution<float> spread(0.0f, 0.005f);
  for (int i = 0; i < 400; ++i) {
    cloud.push_back(joint.cast<float>() + Eigen::Vector3f{spread(rng), spread(rng), spread(rng)});
    cloud.push_back(Eigen::Vector3f(-0.2f, 0.1f, 0.05f) +
                    Eigen::Vector3f{spread(rng), spread(rng), spread(rng)});
  }
  const auto observations = observe(views, joint, 0.0, 5);
  const auto result = triangulate_paper(cloud, views, observations, PaperTriangulationOptions{});
  ASSERT_TRUE(result.valid) << result.failure;
  // The blob is symmetric about the joint: its median lies within a millimetre or so of it.
  EXPECT_LT((result.position - joint).norm(), 2e-3);
  EXPECT_GE(result.views_used.size(), 5u);

  const std::vector<LandmarkObservation> too_few(observations.begin(), observations.begin() + 4);
  const auto starved = triangulate_paper(cloud, views, too_few, PaperTriangulationOptions{});
  EXPECT_FALSE(starved.valid);
  EXPECT_NE(starved.failure.find("4 views"), std::string::npos);
}

TEST(Triangulate, BadViewIndexIsAnError) {
  const auto views = testing::ring_of_cameras(3, 2.0);
  const std::vector<LandmarkObservation> bad = {{0, {1, 1}, 1}, {9, {1, 1}, 1}, {1, {2, 2}, 1}};
  EXPECT_THROW(triangulate_robust(views, bad, RobustTriangulationOptions{}), Error);
}

}  // namespace
}  // namespace hs
