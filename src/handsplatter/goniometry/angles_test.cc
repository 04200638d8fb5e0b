#include "handsplatter/goniometry/angles.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace hs {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

// A right hand with the palm in the z = 0 plane, fingers along +y, palmar side +z (mm). Each
// finger's bones rotate toward +z by its joint's flexion; abduction tilts them in the x-y plane.
struct SyntheticHand {
  double mcp = 0, pip = 0, dip = 0, abduction = 0;
  double thumb_mcp = 0, thumb_ip = 0;
  // How far the thumb's flexion axis is turned from palmar x bone toward the palm's inward
  // normal: about 50 degrees on the WebXR rig, more in opposition.
  double thumb_pronation = 50;

  HandLandmarks3 points() const {
    HandLandmarks3 p;
    p[0] = {0, 0, 0};
    const double mcp_x[4] = {30, 10, -10, -28};  // index (radial, +x) to small
    for (int f = 0; f < 4; ++f) {
      const int base = 5 + 4 * f;
      p[base] = {mcp_x[f], 80, 0};
      // Each finger continues its wrist -> MCP ray, abducted in the palm plane; flexion turns it
      // about the axis forward x palmar, which takes forward toward +z.
      const Eigen::Vector3d forward =
          Eigen::AngleAxisd(abduction * kRad, Eigen::Vector3d::UnitZ()) * p[base].normalized();
      const Eigen::Vector3d axis = forward.cross(Eigen::Vector3d::UnitZ());
      double total = 0;
      const double flex[3] = {mcp, pip, dip};
      const double length[3] = {45, 25, 20};
      for (int b = 0; b < 3; ++b) {
        total += flex[b];
        p[base + b + 1] = p[base + b] + length[b] * (Eigen::AngleAxisd(total * kRad, axis) * forward);
      }
    }
    // The thumb lies in front of the palm (+z) and flexes back toward it, about an axis between
    // palmar x bone and the palm's inward normal (-z).
    p[1] = {25, 15, 5};
    p[2] = {50, 40, 20};
    const Eigen::Vector3d thumb_axis = (p[2] - p[1]).normalized();
    const Eigen::Vector3d palmar_x_bone = Eigen::Vector3d::UnitZ().cross(thumb_axis).normalized();
    const Eigen::Vector3d inward =  // -z, made perpendicular to the bone like the hinge
        -(Eigen::Vector3d::UnitZ() - thumb_axis.z() * thumb_axis).normalized();
    const Eigen::Vector3d hinge = std::cos(thumb_pronation * kRad) * palmar_x_bone +
                                  std::sin(thumb_pronation * kRad) * inward;
    double total = thumb_mcp;
    p[3] = p[2] + 30 * (Eigen::AngleAxisd(total * kRad, hinge) * thumb_axis);
    total += thumb_ip;
    p[4] = p[3] + 25 * (Eigen::AngleAxisd(total * kRad, hinge) * thumb_axis);
    return p;
  }
};

HandLandmarks3 mirrored(HandLandmarks3 p) {
  for (auto& q : p) q.x() = -q.x();
  return p;
}

double anatomical(const HandLandmarks3& p, Finger f, Joint j, Handedness h = Handedness::kRight) {
  const auto a = joint_angle_deg(p, {f, j}, AngleDefinition::kAnatomical, h);
  EXPECT_TRUE(a.has_value());
  return a.value_or(NAN);
}

TEST(Angles, AnatomicalRecoversSetFlexionWithSign) {
  SyntheticHand hand{.mcp = 35, .pip = 50, .dip = -12, .thumb_mcp = 20, .thumb_ip = -10};
  const HandLandmarks3 p = hand.points();
  for (Finger f : {Finger::kIndex, Finger::kMiddle, Finger::kRing, Finger::kSmall}) {
    EXPECT_NEAR(anatomical(p, f, Joint::kMCP), 35, 1e-9);
    EXPECT_NEAR(anatomical(p, f, Joint::kPIP), 50, 1e-9);
    EXPECT_NEAR(anatomical(p, f, Joint::kDIP), -12, 1e-9);  // hyperextension is negative
  }
  EXPECT_NEAR(anatomical(p, Finger::kThumb, Joint::kMCP), 20, 1e-9);
  EXPECT_NEAR(anatomical(p, Finger::kThumb, Joint::kIP), -10, 1e-9);  // hyperextended
}

TEST(Angles, ThumbInOppositionKeepsItsSign) {
  // Turned past the palm's normal, the thumb's flexion axis points against palmar x bone, the
  // fingers' reference: signed by that, a flexed thumb would read hyperextended.
  for (double pronation : {20.0, 50.0, 80.0, 100.0}) {
    SyntheticHand hand{.thumb_mcp = 25, .thumb_ip = -15, .thumb_pronation = pronation};
    for (Handedness h : {Handedness::kRight, Handedness::kLeft}) {
      const HandLandmarks3 p = h == Handedness::kRight ? hand.points() : mirrored(hand.points());
      EXPECT_NEAR(anatomical(p, Finger::kThumb, Joint::kMCP, h), 25, 1e-9) << pronation;
      EXPECT_NEAR(anatomical(p, Finger::kThumb, Joint::kIP, h), -15, 1e-9) << pronation;
    }
  }
}

TEST(Angles, AnatomicalKeepsItsSignInAFist) {
  // Past 90 degrees of MCP + PIP the middle phalanx points into the palm: the DIP's flexion must
  // still read positive (a plane spanned by that bone and the palm normal would flip it).
  SyntheticHand fist{.mcp = 80, .pip = 95, .dip = 60, .abduction = 5};
  const HandLandmarks3 p = fist.points();
  for (Finger f : {Finger::kIndex, Finger::kSmall}) {
    EXPECT_NEAR(anatomical(p, f, Joint::kPIP), 95, 1e-9);
    EXPECT_NEAR(anatomical(p, f, Joint::kDIP), 60, 1e-9);
  }
}

TEST(Angles, AbductionBarelyMovesTheFlexion) {
  // 8 degrees of abduction: PIP and DIP are exact (their proximal bone abducts with them); the
  // MCP is measured against the wrist -> MCP line, so it reads atan(tan 35 / cos 8) = 35.26.
  SyntheticHand hand{.mcp = 35, .pip = 50, .dip = 10, .abduction = 8};
  const HandLandmarks3 p = hand.points();
  EXPECT_NEAR(anatomical(p, Finger::kMiddle, Joint::kPIP), 50, 1e-9);
  EXPECT_NEAR(anatomical(p, Finger::kMiddle, Joint::kDIP), 10, 1e-9);
  EXPECT_NEAR(anatomical(p, Finger::kMiddle, Joint::kMCP),
              std::atan(std::tan(35 * kRad) / std::cos(8 * kRad)) / kRad, 1e-9);
}

TEST(Angles, LeftHandIsTheMirrorImage) {
  SyntheticHand hand{.mcp = 20, .pip = 40, .dip = 10};
  const HandLandmarks3 p = mirrored(hand.points());
  EXPECT_NEAR(anatomical(p, Finger::kRing, Joint::kMCP, Handedness::kLeft), 20, 1e-9);
  EXPECT_NEAR(anatomical(p, Finger::kRing, Joint::kDIP, Handedness::kLeft), 10, 1e-9);
  // Calling it a right hand flips the palm, and with it every sign.
  EXPECT_NEAR(anatomical(p, Finger::kRing, Joint::kPIP, Handedness::kRight), -40, 1e-9);
}

TEST(Angles, PaperAngleIsUnsignedAndUsesTheWristForMcp) {
  SyntheticHand hand{.mcp = 0, .pip = 30, .dip = -15};
  HandLandmarks3 p = hand.points();
  const auto pip = joint_angle_deg(p, {Finger::kMiddle, Joint::kPIP}, AngleDefinition::kPaper,
                                   Handedness::kRight);
  const auto dip = joint_angle_deg(p, {Finger::kMiddle, Joint::kDIP}, AngleDefinition::kPaper,
                                   Handedness::kRight);
  EXPECT_NEAR(*pip, 30, 1e-9);
  EXPECT_NEAR(*dip, 15, 1e-9);
  // The straight finger continues its wrist -> MCP ray: the paper's MCP angle is 0.
  const auto mcp = joint_angle_deg(p, {Finger::kMiddle, Joint::kMCP}, AngleDefinition::kPaper,
                                   Handedness::kRight);
  EXPECT_NEAR(*mcp, 0.0, 1e-9);
  // Flexed or hyperextended, the paper's angle is the same: it has no sign.
  SyntheticHand up{.mcp = 20}, down{.mcp = -20};
  EXPECT_NEAR(*joint_angle_deg(up.points(), {Finger::kRing, Joint::kMCP}, AngleDefinition::kPaper,
                               Handedness::kRight),
              *joint_angle_deg(down.points(), {Finger::kRing, Joint::kMCP},
                               AngleDefinition::kPaper, Handedness::kRight),
              1e-9);
}

TEST(Angles, HingeIgnoresAbductionAndRejectsDegenerateInput) {
  // 30 degrees of flexion about +x with a sideways component in the distal bone.
  const Eigen::Vector3d u(0, 1, 0);
  const Eigen::Vector3d v(0.4, std::cos(30 * kRad), std::sin(30 * kRad));
  EXPECT_NEAR(*flexion_about_deg(u, v, {1, 0, 0}), 30, 1e-9);
  EXPECT_NEAR(*flexion_about_deg(u, v, {-2, 0, 0}), -30, 1e-9);
  EXPECT_FALSE(flexion_about_deg({0, 0, 0}, v, {1, 0, 0}).has_value());
  EXPECT_FALSE(flexion_about_deg(u, v, {0, 2, 0}).has_value());  // axis along the bone
  EXPECT_FALSE(joint_angle_deg(SyntheticHand{}.points(), {Finger::kThumb, Joint::kCMC},
                               AngleDefinition::kAnatomical, Handedness::kRight)
                   .has_value());
}

TEST(HandModel, NamesAndTopology) {
  EXPECT_EQ(measured_joints().size(), 14u);
  EXPECT_EQ(landmark_of({Finger::kRing, Joint::kDIP}), 15);
  EXPECT_EQ(landmark_of({Finger::kThumb, Joint::kIP}), 3);
  EXPECT_FALSE(landmark_of({Finger::kIndex, Joint::kIP}).has_value());
  EXPECT_EQ(proximal_landmark(9), 0);
  EXPECT_EQ(proximal_landmark(10), 9);
  EXPECT_EQ(proximal_landmark(1), 0);
  EXPECT_EQ(distal_landmark(19), 20);
  EXPECT_EQ(finger_of_landmark(17), Finger::kSmall);
  EXPECT_EQ(landmark_name(7), "index_dip");
  EXPECT_EQ(finger_from_name("small"), Finger::kSmall);
  EXPECT_EQ(joint_from_name("IP"), Joint::kIP);
  EXPECT_FALSE(finger_from_name("pinky").has_value());
}

}  // namespace
}  // namespace hs
