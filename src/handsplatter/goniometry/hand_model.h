// Names and topology shared by every stage: fingers, joints, MediaPipe's 21 landmarks.
//
// Landmark order (MediaPipe Hands): 0 wrist; thumb 1 CMC, 2 MCP, 3 IP, 4 tip; index 5 MCP, 6 PIP,
// 7 DIP, 8 tip; middle 9-12; ring 13-16; small 17-20. The CSV spellings of fingers and joints
// (thumb index middle ring small; CMC MCP PIP DIP IP) are the ones clinicians' tables use.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "handsplatter/core/describe.h"

namespace hs {

constexpr int kNumLandmarks = 21;
using HandLandmarks3 = std::array<Eigen::Vector3d, kNumLandmarks>;

enum class Finger { kThumb = 0, kIndex = 1, kMiddle = 2, kRing = 3, kSmall = 4 };
enum class Joint { kCMC, kMCP, kPIP, kDIP, kIP };
enum class Handedness { kLeft, kRight };

std::string_view finger_name(Finger finger);
std::string_view joint_name(Joint joint);
std::string_view handedness_name(Handedness hand);  // "left" / "right"
constexpr Handedness other_hand(Handedness hand) {
  return hand == Handedness::kRight ? Handedness::kLeft : Handedness::kRight;
}
std::optional<Finger> finger_from_name(std::string_view name);
std::optional<Joint> joint_from_name(std::string_view name);
std::optional<Handedness> handedness_from_name(std::string_view name);
HS_DESCRIBE_ENUM(Handedness, handedness_name, handedness_from_name)

struct JointId {
  Finger finger;
  Joint joint;
  bool operator==(const JointId&) const = default;
};

// The joints HandSplatter reports, radial to ulnar: thumb MCP, IP; then MCP, PIP, DIP of each
// finger (14 joints). The thumb CMC is not among them: its motion is a saddle, not a hinge, and
// the 21 landmarks give no trapezium reference to measure it against.
const std::vector<JointId>& measured_joints();

// Landmark index of a joint (e.g. index PIP -> 6); nullopt for joints MediaPipe has no point for.
std::optional<int> landmark_of(JointId joint);
// The landmark proximal and distal to a joint's landmark along its ray (wrist for finger MCPs).
int proximal_landmark(int landmark);
int distal_landmark(int landmark);
Finger finger_of_landmark(int landmark);
std::string_view landmark_name(int landmark);  // e.g. "index_pip"

}  // namespace hs
