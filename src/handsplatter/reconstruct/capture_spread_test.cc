#include "handsplatter/reconstruct/capture_spread.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "handsplatter/reconstruct/test_scene.h"

namespace hs {
namespace {

using testing::looking_at;

constexpr double kDeg = std::numbers::pi / 180;

// `count` cameras on an arc of `span_deg` at `distance` from the origin, each looking at it.
std::vector<PosedCamera> arc(int count, double span_deg, double distance = 4.0) {
  std::vector<PosedCamera> views;
  for (int i = 0; i < count; ++i) {
    const double a = (-span_deg / 2 + span_deg * i / std::max(1, count - 1)) * kDeg;
    views.push_back(looking_at(make_pinhole(600, 600, 320, 240, 640, 480),
                               {distance * std::sin(a), 0.075 * distance, distance * std::cos(a)},
                               Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY()));
  }
  return views;
}

TEST(CaptureSpread, AWalkedArcHasItsPositionsAndItsSpan) {
  const CaptureSpread s = capture_spread(arc(24, 170));
  EXPECT_EQ(s.views, 24);
  EXPECT_EQ(s.positions, 24);
  EXPECT_NEAR(s.arc_deg, 167, 2);  // seen from the aimed-at point, below the cameras
  EXPECT_FALSE(capture_problem(s).has_value());
  // Any unit: COLMAP's models are up to scale.
  std::vector<PosedCamera> scaled = arc(24, 170, 4000.0);
  EXPECT_EQ(capture_spread(scaled).positions, 24);
  EXPECT_NEAR(capture_spread(scaled).arc_deg, s.arc_deg, 1e-6);
}

TEST(CaptureSpread, AStereoPairsFramesAreTwoPositions) {
  // Ten frames from two cameras 10% of the distance apart, each aimed a little differently.
  std::mt19937 rng(3);
  std::normal_distribution<double> aim(0, 0.05), jitter(0, 0.01);
  std::vector<PosedCamera> views;
  for (int i = 0; i < 10; ++i) {
    const double x = i % 2 == 0 ? -0.2 : 0.2;
    const Eigen::Vector3d centre{x + jitter(rng), 0.3 + jitter(rng), 4.0 + jitter(rng)};
    const Eigen::Vector3d target{aim(rng), aim(rng), aim(rng)};
    views.push_back(looking_at(make_pinhole(600, 600, 320, 240, 640, 480), centre, target,
                               Eigen::Vector3d::UnitY()));
  }
  const CaptureSpread s = capture_spread(views);
  EXPECT_EQ(s.positions, 2);
  EXPECT_LT(s.arc_deg, 10);
  const auto problem = capture_problem(s);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("10 registered views were taken from 2 positions"), std::string::npos) << *problem;
  EXPECT_NE(problem->find("180 degree arc"), std::string::npos) << *problem;
}

TEST(CaptureSpread, ANarrowArcOrOneSpotIsAProblem) {
  EXPECT_TRUE(capture_problem(capture_spread(arc(8, 20))).has_value());   // 8 positions, 20 degrees
  EXPECT_TRUE(capture_problem(capture_spread(arc(3, 120))).has_value());  // 3 positions
  EXPECT_FALSE(capture_problem(capture_spread(arc(6, 60))).has_value());
  // A burst from one spot, turning the phone: one position, and no arc.
  std::vector<PosedCamera> burst;
  for (int i = 0; i < 6; ++i) {
    burst.push_back(looking_at(make_pinhole(600, 600, 320, 240, 640, 480), {0, 0.3, 4},
                               {0.1 * i, 0, 0}, Eigen::Vector3d::UnitY()));
  }
  const CaptureSpread s = capture_spread(burst);
  EXPECT_EQ(s.positions, 1);
  EXPECT_NE(capture_problem(s)->find("1 position spanning"), std::string::npos) << *capture_problem(s);
}

TEST(CaptureSpread, ParallelAxesHaveNoSceneAndNoArc) {
  std::vector<PosedCamera> views;
  for (int i = 0; i < 5; ++i) {
    views.push_back(looking_at(make_pinhole(600, 600, 320, 240, 640, 480), {double(i), 0, 0},
                               {double(i), 0, 10}, Eigen::Vector3d::UnitY()));
  }
  const CaptureSpread s = capture_spread(views);
  EXPECT_EQ(s.positions, 5);
  EXPECT_EQ(s.arc_deg, 0);
  EXPECT_TRUE(capture_problem(s).has_value());
}

}  // namespace
}  // namespace hs
