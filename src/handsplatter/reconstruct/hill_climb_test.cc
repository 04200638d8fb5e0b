#include "handsplatter/reconstruct/hill_climb.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

// Points on the surface of a cylinder of radius `radius` along x, from x = 0 to x = 1 (a finger
// as splat means see it: a shell), plus a little noise.
std::vector<Eigen::Vector3f> finger_shell(int count, double radius, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> along(0.0, 1.0), around(0.0, 2 * std::numbers::pi);
  std::normal_distribution<double> noise(0.0, 0.0005);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < count; ++i) {
    const double t = around(rng);
    points.push_back(Eigen::Vector3d{along(rng), radius * std::cos(t) + noise(rng),
                                     radius * std::sin(t) + noise(rng)}.cast<float>());
  }
  return points;
}

TEST(HillClimb, FrameIsThePrincipalAxisWithUnitExtent) {
  const auto points = finger_shell(4000, 0.04, 1);
  const HandFrame frame = hand_frame(points);
  EXPECT_GT(std::abs(frame.axis.x()), 0.999);
  EXPECT_NEAR(frame.length, 1.0, 0.01);
  EXPECT_NEAR(frame.centroid.x(), 0.5, 0.02);
  EXPECT_THROW(hand_frame({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}), Error);
}

TEST(HillClimb, KdTreeDensityMatchesBruteForce) {
  const auto points = finger_shell(3000, 0.04, 2);
  const HandFrame frame = hand_frame(points);
  const DensityField field(points, frame);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> where(-0.5, 0.5);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d x{where(rng), 0.1 * where(rng), 0.1 * where(rng)};
    for (double r : {0.005, 0.015, 0.03}) {
      EXPECT_EQ(field.density(x, r), density_brute_force(points, frame, x, r));
    }
  }
}

TEST(HillClimb, JointOutsideTheFingerClimbsOntoItAcrossTheAxisOnly) {
  const auto points = finger_shell(20000, 0.04, 4);
  const HandFrame frame = hand_frame(points);
  const DensityField field(points, frame);
  // 1.2 cm (normalised) outside the shell, beside the finger's middle.
  const Eigen::Vector3d start = frame.to_world({0.0, 0.0, 0.0}) + Eigen::Vector3d(0, 0, 0.052);
  HillClimbOptions options;
  const HillClimbResult result = hill_climb(field, start, options);
  EXPECT_GT(result.steps, 0);
  EXPECT_GT(result.density_end, result.density_start);
  const double distance_before = std::abs(start.tail<2>().norm() - 0.04);
  const double distance_after = std::abs(result.position.tail<2>().norm() - 0.04);
  EXPECT_LT(distance_after, distance_before);
  // Never along the finger: the step plane is orthogonal to the principal axis.
  EXPECT_NEAR((result.position - start).dot(frame.axis), 0.0, 1e-12);
  // Each step is delta long in normalised units.
  EXPECT_LE((result.position - start).norm(), result.steps * options.step * frame.length + 1e-12);
}

TEST(HillClimb, StopsWhereThereIsNoDensity) {
  const auto points = finger_shell(5000, 0.04, 5);
  const DensityField field(points, hand_frame(points));
  const Eigen::Vector3d far_away(0.5, 0.0, 0.5);
  const HillClimbResult result = hill_climb(field, far_away, HillClimbOptions{});
  EXPECT_EQ(result.steps, 0);
  EXPECT_EQ(result.position, far_away);
  HillClimbOptions bad;
  bad.directions = 2;
  EXPECT_THROW(hill_climb(field, far_away, bad), UsageError);
}

}  // namespace
}  // namespace hs
