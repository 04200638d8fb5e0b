#include "handsplatter/goniometry/angles.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

namespace hs {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

// A right hand with the palm in the z = 0 plane, fingers along +y, palmar side +z (mm). Each
// finger's bones rotate toward +z by its joint's flexion; abduction tilts them in the x-y plane.
struct SyntheticHand {
  double mcp = 0, pip = 0, dip = 0, abduction = 0;
  double thumb_mcp = 0, thumb_ip = 0;
  // How far the thumb's hinge is turned about its metacarpal from the axis that flexes it
  // straight toward the palm's centre: a real thumb's plane is tilted by its pronation.
  double thumb_pronation = 30;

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
    // The thumb lies in front of the palm (+z), pointing distally and radially; flexion turns
    // it about one hinge toward the palm and across it (its tip toward the palm's centre).
    p[1] = {25, 15, 5};
    p[2] = {50, 40, 20};
    const Eigen::Vector3d thumb_axis = (p[2] - p[1]).normalized();
    const Eigen::Vector3d centre = (p[0] + p[5] + p[9] + p[13] + p[17]) / 5.0;
    const Eigen::Vector3d toward = thumb_axis.cross(centre - p[2]).normalized();
    const Eigen::Vector3d hinge = Eigen::AngleAxisd(thumb_pronation * kRad, thumb_axis) * toward;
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

double palm_distance(const HandLandmarks3& p, int landmark) {
  return (p[landmark] - palm_centre(p)).norm();
}

// Any rigid placement of the hand: the thumb's sign must not depend on the frame.
HandLandmarks3 moved(HandLandmarks3 p) {
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()) *
       Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitX())).toRotationMatrix();
  for (auto& q : p) q = r * q + Eigen::Vector3d(100, -40, 700);
  return p;
}

TEST(Angles, ThumbFlexedTowardThePalmIsPositiveForEitherHandAndInAnyFrame) {
  // Flexion brings the thumb's tip toward the palm; hyperextension takes it away. Whatever the
  // pronation of its hinge, the side the hand is called, or the frame and handedness of the
  // coordinates, the first reads positive and the second negative.
  for (double pronation : {-60.0, -30.0, 0.0, 30.0, 60.0}) {
    const SyntheticHand straight{.thumb_pronation = pronation};
    const SyntheticHand flexed{.thumb_mcp = 25, .thumb_ip = 35, .thumb_pronation = pronation};
    const SyntheticHand hyper{.thumb_mcp = -10, .thumb_ip = -20, .thumb_pronation = pronation};
    ASSERT_LT(palm_distance(flexed.points(), 4), palm_distance(straight.points(), 4) - 5);
    ASSERT_GT(palm_distance(hyper.points(), 4), palm_distance(straight.points(), 4));
    for (Handedness h : {Handedness::kRight, Handedness::kLeft}) {
      for (bool mirror : {false, true}) {
        for (bool move : {false, true}) {
          auto place = [&](const SyntheticHand& hand) {
            HandLandmarks3 p = mirror ? mirrored(hand.points()) : hand.points();
            return move ? moved(p) : p;
          };
          const std::string at = "pronation " + std::to_string(pronation) + " " +
                                 std::string(handedness_name(h)) + (mirror ? " mirrored" : "") +
                                 (move ? " moved" : "");
          EXPECT_NEAR(anatomical(place(flexed), Finger::kThumb, Joint::kMCP, h), 25, 1e-9) << at;
          EXPECT_NEAR(anatomical(place(flexed), Finger::kThumb, Joint::kIP, h), 35, 1e-9) << at;
          EXPECT_NEAR(anatomical(place(hyper), Finger::kThumb, Joint::kMCP, h), -10, 1e-9) << at;
          EXPECT_NEAR(anatomical(place(hyper), Finger::kThumb, Joint::kIP, h), -20, 1e-9) << at;
        }
      }
    }
  }
}

TEST(Angles, ThumbCurledOverTheFingersOfAFistReadsFlexed) {
  // A fist's thumb: the metacarpal in front of the palm, the proximal phalanx lying across the
  // index and middle fingers' middle phalanges, the distal one curled down toward the palm. Built
  // point by point (right hand: palm z = 0, fingers +y, palmar +z, radial +x).
  HandLandmarks3 p = SyntheticHand{.mcp = 85, .pip = 100, .dip = 60}.points();
  p[1] = {25, 15, 5};
  p[2] = {38, 45, 30};   // MCP: distal, radial, in front of the palm
  p[3] = {12, 62, 42};   // IP: across toward the ulnar side, over the curled fingers
  p[4] = {-6, 62, 30};   // tip: on toward the ulnar side and down toward the palm
  EXPECT_GT(anatomical(p, Finger::kThumb, Joint::kMCP), 30);
  EXPECT_GT(anatomical(p, Finger::kThumb, Joint::kIP), 20);
  EXPECT_GT(anatomical(mirrored(p), Finger::kThumb, Joint::kMCP, Handedness::kLeft), 30);
  EXPECT_GT(anatomical(mirrored(p), Finger::kThumb, Joint::kIP, Handedness::kLeft), 20);
}

// MediaPipe's 21 world landmarks of each real photo in testdata/ (SOURCES.md says what each
// shows), by file name.
std::map<std::string, HandLandmarks3> real_world_landmarks() {
  std::ifstream in(HS_TEST_SOURCE_DIR "/src/handsplatter/goniometry/testdata/real_thumbs_oracle_full.jsonl");
  EXPECT_TRUE(in.good());
  std::map<std::string, HandLandmarks3> out;
  std::string line;
  while (std::getline(in, line)) {
    const nlohmann::json photo = nlohmann::json::parse(line);
    const nlohmann::json& world = photo.at("hands").at(0).at("world_landmarks");
    HandLandmarks3 p;
    for (int l = 0; l < kNumLandmarks; ++l) {
      p[l] = {world[l][0].get<double>(), world[l][1].get<double>(), world[l][2].get<double>()};
    }
    out[photo.at("image").get<std::string>()] = p;
  }
  return out;
}

TEST(Angles, RealPhotosThumbsReadWhatThePhotosShow) {
  // MediaPipe's world landmarks are its model's picture of a real hand, not a rig's: the thumb's
  // sign must read from them what a clinician sees. The side is irrelevant to the thumb's rule;
  // both are tried.
  const auto photos = real_world_landmarks();
  ASSERT_EQ(photos.size(), 5u);
  auto thumb = [&](const std::string& photo, Joint joint) {
    const auto left = joint_angle_deg(photos.at(photo), {Finger::kThumb, joint},
                                      AngleDefinition::kAnatomical, Handedness::kLeft);
    const auto right = joint_angle_deg(photos.at(photo), {Finger::kThumb, joint},
                                       AngleDefinition::kAnatomical, Handedness::kRight);
    EXPECT_EQ(left, right) << photo;
    return left.value_or(NAN);
  };
  // Flexed thumbs (their MCP and IP both bent toward the palm): positive, the IP clearly so.
  // pointing_up.jpg: tucked across the middle finger's middle phalanx (reads MCP 7.7, IP 20.7).
  EXPECT_GT(thumb("pointing_up.jpg", Joint::kMCP), 0);
  EXPECT_GT(thumb("pointing_up.jpg", Joint::kIP), 10);
  // victory.jpg: across the curled ring and small fingers (reads MCP 20.4, IP 43.3).
  EXPECT_GT(thumb("victory.jpg", Joint::kMCP), 10);
  EXPECT_GT(thumb("victory.jpg", Joint::kIP), 25);
  // Thumbs up: straight thumbs, within MediaPipe's scatter of 0 and never a flexed thumb's sum
  // (thumbs_up_1920x1280.png reads 14.3, 14.9; thumb_up_640x521.jpg 5.3, -3.9, its tip bent a
  // little back; hand_640x427.jpg -11.3, 7.1).
  for (const std::string photo : {"thumbs_up_1920x1280.png", "thumb_up_640x521.jpg", "hand_640x427.jpg"}) {
    EXPECT_LT(std::abs(thumb(photo, Joint::kMCP)), 20) << photo;
    EXPECT_LT(std::abs(thumb(photo, Joint::kIP)), 20) << photo;
    EXPECT_LT(thumb(photo, Joint::kMCP) + thumb(photo, Joint::kIP),
              thumb("victory.jpg", Joint::kMCP) + thumb("victory.jpg", Joint::kIP) - 20) << photo;
  }
  EXPECT_LT(thumb("thumb_up_640x521.jpg", Joint::kIP), 0);
}

TEST(Angles, RealPhotosFingersReadWhatThePhotosShow) {
  // The fingers' rule, on the same real photos: a curled finger's PIP reads flexed, a straight
  // one near 0. Each photo's side as the photo shows it (MediaPipe labels the un-mirrored image:
  // "Left" is a right hand).
  const auto photos = real_world_landmarks();
  auto pip = [&](const std::string& photo, Handedness hand, Finger finger) {
    return joint_angle_deg(photos.at(photo), {finger, Joint::kPIP}, AngleDefinition::kAnatomical, hand)
        .value_or(NAN);
  };
  const std::vector<Finger> fingers = {Finger::kIndex, Finger::kMiddle, Finger::kRing, Finger::kSmall};
  // Thumbs up: every finger curled into the fist (PIPs read 74-112).
  for (const auto& [photo, hand] : std::vector<std::pair<std::string, Handedness>>{
           {"thumbs_up_1920x1280.png", Handedness::kRight},
           {"thumb_up_640x521.jpg", Handedness::kLeft},
           {"hand_640x427.jpg", Handedness::kRight}}) {
    for (Finger f : fingers) EXPECT_GT(pip(photo, hand, f), 60) << photo << " " << finger_name(f);
  }
  // pointing_up.jpg (a left hand): the index straight (reads 4), the others curled (84-93).
  EXPECT_LT(std::abs(pip("pointing_up.jpg", Handedness::kLeft, Finger::kIndex)), 20);
  for (Finger f : {Finger::kMiddle, Finger::kRing, Finger::kSmall}) {
    EXPECT_GT(pip("pointing_up.jpg", Handedness::kLeft, f), 60) << finger_name(f);
  }
  // victory.jpg (a right hand): index and middle straight in the V (-4, 11), ring and small
  // curled under the thumb (95, 92).
  for (Finger f : {Finger::kIndex, Finger::kMiddle}) {
    EXPECT_LT(std::abs(pip("victory.jpg", Handedness::kRight, f)), 20) << finger_name(f);
  }
  for (Finger f : {Finger::kRing, Finger::kSmall}) {
    EXPECT_GT(pip("victory.jpg", Handedness::kRight, f), 60) << finger_name(f);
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
