#include "handsplatter/handfit/hand_model.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "handsplatter/core/error.h"
#include "handsplatter/goniometry/angles.h"
#include "handsplatter/handfit/test_hand.h"

namespace hs::handfit {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// A flat palm in the xy plane: wrist at the origin, index MCP on +x, small MCP below it, so the
// palm plane's normal (index - wrist) x (small - wrist) is -z: a right hand's palm faces -z.
HandParameters flat_hand() {
  HandParameters p;
  const std::array<Eigen::Vector3d, 6> palm = {
      Eigen::Vector3d(0, 0, 0),    Eigen::Vector3d(10, 20, 0),   Eigen::Vector3d(80, 0, 0),
      Eigen::Vector3d(80, -20, 0), Eigen::Vector3d(78, -40, 0),  Eigen::Vector3d(75, -60, 0)};
  for (int k = 0; k < 6; ++k) {
    for (int c = 0; c < 3; ++c) p.palm[3 * k + c] = palm[k][c];
  }
  for (auto& f : p.fingers) f = {0, 0, 0, 0, 40, 25, 20};
  p.thumb = {1, 0, 0, 0, 0, 0, 40, 30, 25};
  return p;
}

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-9) {
  EXPECT_LT((a - b).norm(), tol) << a.transpose() << " vs " << b.transpose();
}

TEST(HandModel, StraightFingerRunsAlongItsMetacarpal) {
  const auto j = joint_centres(flat_hand(), Handedness::kRight);
  expect_near(j[5], {80, 0, 0});
  expect_near(j[6], {120, 0, 0});
  expect_near(j[7], {145, 0, 0});
  expect_near(j[8], {165, 0, 0});
}

TEST(HandModel, FlexionTurnsTowardThePalm) {
  // Right hand: the palm faces -z (see flat_hand). MCP 90: the proximal phalanx points -z;
  // PIP another 90: the middle phalanx points back along -x; DIP 90: the tip points +z.
  HandParameters p = flat_hand();
  p.fingers[0][kMcpFlexion] = 90 * kDeg;
  p.fingers[0][kPipFlexion] = 90 * kDeg;
  p.fingers[0][kDipFlexion] = 90 * kDeg;
  const auto j = joint_centres(p, Handedness::kRight);
  expect_near(j[6], {80, 0, -40});
  expect_near(j[7], {55, 0, -40});
  expect_near(j[8], {55, 0, -20});
  // A left hand with the same points has its palm on the other side.
  const auto left = joint_centres(p, Handedness::kLeft);
  expect_near(left[6], {80, 0, 40});
}

TEST(HandModel, AbductionTurnsInThePalmPlane) {
  HandParameters p = flat_hand();
  p.fingers[0][kAbduction] = 90 * kDeg;  // right-handed about the palmar normal (-z): toward -y
  expect_near(joint_centres(p, Handedness::kRight)[6], {80, -40, 0});
}

TEST(HandModel, ThumbHingesTowardThePalmsCentre) {
  // Thumb metacarpal along +x from the CMC at (10, 20, 0); the palm's centre (wrist and four
  // MCPs) is at (62.6, -24, 0), so zero pronation puts the hinge axis on metacarpal x (centre -
  // CMC), -z, and 90 of MCP flexion turns the phalanx toward the centre's side, to -y.
  HandParameters p = flat_hand();
  p.thumb[kThumbMcpFlexion] = 90 * kDeg;
  auto j = joint_centres(p, Handedness::kRight);
  expect_near(j[2], {50, 20, 0});
  expect_near(j[3], {50, -10, 0});
  expect_near(j[4], {50, -35, 0});
  // Pronation by 90 turns the axis about the metacarpal (+x) from -z to +y: the bend goes -z.
  p.thumb[kPronation] = 90 * kDeg;
  j = joint_centres(p, Handedness::kRight);
  expect_near(j[3], {50, 20, -30});
}

TEST(HandModel, LandmarkOffsetsSlideAlongTheBones) {
  HandParameters p = flat_hand();
  p.fingers[0][kMcpFlexion] = 90 * kDeg;
  p.offsets = {0.25, -0.1, -0.2, 0.1, -0.5};
  const auto j = joint_centres(p, Handedness::kRight);
  const auto l = predicted_landmarks(p, Handedness::kRight);
  expect_near(l[5], j[5] + Eigen::Vector3d(0, 0, -10));  // 0.25 of the proximal phalanx, distal
  expect_near(l[6], j[6] + Eigen::Vector3d(0, 0, 4));    // 0.1 of it, proximal
  expect_near(l[7], j[7] + Eigen::Vector3d(0, 0, 5));    // 0.2 of the middle phalanx, proximal
  expect_near(l[8], j[8]);
  expect_near(l[2], j[2] + Eigen::Vector3d(4, 0, 0));    // along the thumb's metacarpal
  expect_near(l[3], j[3] + Eigen::Vector3d(-15, 0, 0));  // half the proximal phalanx back
  expect_near(l[0], j[0]);
  expect_near(l[1], j[1]);
}

TEST(HandModel, TheAnatomicalDefinitionReadsTheModelsAngles) {
  // The one angle code path: angles.cc on the joint centres gives the model's flexion.
  const HandParameters p = testing::test_hand(35, 60, 25, 20, 30);
  const auto j = joint_centres(p, Handedness::kRight);
  for (Finger finger : {Finger::kIndex, Finger::kMiddle, Finger::kRing, Finger::kSmall}) {
    const int f = static_cast<int>(finger) - 1;
    EXPECT_NEAR(*joint_angle_deg(j, {finger, Joint::kPIP}, AngleDefinition::kAnatomical, Handedness::kRight),
                60, 0.5) << f;
    EXPECT_NEAR(*joint_angle_deg(j, {finger, Joint::kDIP}, AngleDefinition::kAnatomical, Handedness::kRight),
                25, 0.5) << f;
    // The MCP is read against the wrist -> MCP line, which the model's abduction turns from.
    EXPECT_NEAR(*joint_angle_deg(j, {finger, Joint::kMCP}, AngleDefinition::kAnatomical, Handedness::kRight),
                35, 1.0) << f;
  }
  EXPECT_NEAR(*joint_angle_deg(j, {Finger::kThumb, Joint::kMCP}, AngleDefinition::kAnatomical, Handedness::kRight),
              20, 1e-6);
  EXPECT_NEAR(*joint_angle_deg(j, {Finger::kThumb, Joint::kIP}, AngleDefinition::kAnatomical, Handedness::kRight),
              30, 1e-6);
}

TEST(HandModel, ParametersFromPointsInvertTheKinematics) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> flex(-20, 95), abd(-15, 15), thumb(-10, 50);
  for (Handedness hand : {Handedness::kRight, Handedness::kLeft}) {
    for (int trial = 0; trial < 20; ++trial) {
      const std::array<double, 5> a{flex(rng), flex(rng), flex(rng), thumb(rng), thumb(rng)};
      HandParameters p = testing::test_hand(a[0], a[1], a[2], a[3], a[4]);
      for (auto& f : p.fingers) {
        f[kAbduction] = abd(rng) * kDeg;
        f[kMcpFlexion] = flex(rng) * kDeg;
      }
      p.thumb[kPronation] = abd(rng) * 3 * kDeg;
      const auto points = joint_centres(p, hand);
      const HandParameters q = parameters_from_points(points, hand);
      const auto again = joint_centres(q, hand);
      for (int l = 0; l < 21; ++l) expect_near(again[l], points[l], 1e-6);
      for (int f = 0; f < kNumFingers; ++f) {
        for (int k = 0; k < kFingerSize; ++k) EXPECT_NEAR(q.fingers[f][k], p.fingers[f][k], 1e-6);
      }
      EXPECT_NEAR(q.thumb[kThumbMcpFlexion], p.thumb[kThumbMcpFlexion], 1e-6);
      EXPECT_NEAR(q.thumb[kIpFlexion], p.thumb[kIpFlexion], 1e-6);
    }
  }
}

TEST(HandModel, CollinearPalmIsAnError) {
  HandLandmarks3 points;
  for (int l = 0; l < 21; ++l) points[l] = Eigen::Vector3d(l, 0, 0);
  EXPECT_THROW(parameters_from_points(points, Handedness::kRight), Error);
}

}  // namespace
}  // namespace hs::handfit
