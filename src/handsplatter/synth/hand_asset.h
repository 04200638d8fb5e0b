// A posable hand mesh as plain arrays: bind-pose joints, the skinned mesh with its own weights,
// welded so that subdivision sees one connected surface. Two independent models share the layout
// (one skin, 25 joints named as the WebXR Hand Input joints): the WebXR generic hand
// (left.glb / right.glb, MIT) and MakeHuman's hand (makehuman_left.glb / makehuman_right.glb,
// CC0, data/makehuman-hand/README.md). They differ in surface, skin weights and where their
// joints sit, so a method tuned on one can be checked on the other.
//
// Units: millimetres (the file's metres x 1000), in the file's own (armature) frame.
// Joint order is the WebXR XRHand order (see RigJoint); the two files list their skin joints in
// different orders, so joints are matched by node name, never by position in the skin.
//
//   HandAsset left = load_hand_asset(Handedness::kLeft, HandMesh::kMakeHuman);  // or (path, side)
//
// A file that is not a skinned hand of this layout is an hs::Error naming the file and the part
// (accessor, joint, attribute) that is wrong.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <vector>

#include "handsplatter/goniometry/hand_model.h"

namespace hs {

// XRHand order: 0 wrist; thumb 1 metacarpal (at CMC), 2 proximal (MCP), 3 distal (IP), 4 tip;
// then per finger (index 5, middle 10, ring 15, small 20): metacarpal (base, near the wrist),
// proximal (at MCP), intermediate (PIP), distal (DIP), tip.
constexpr int kRigJointCount = 25;
std::string_view rig_joint_name(int joint);  // the glTF node name, e.g. "pinky-finger-tip"

constexpr int kFingerCount = 5;
// First rig joint of a finger's chain: thumb 1 (CMC), the others their metacarpal base.
int finger_first_joint(Finger finger);
// Joints in a finger's chain: 4 for the thumb (CMC, MCP, IP, tip), 5 for the others.
int finger_joint_count(Finger finger);

enum class HandMesh { kWebXR, kMakeHuman };
std::string_view hand_mesh_name(HandMesh mesh);  // "webxr", "makehuman"
std::optional<HandMesh> hand_mesh_from_name(std::string_view name);
HS_DESCRIBE_ENUM(HandMesh, hand_mesh_name, hand_mesh_from_name)

struct HandAsset {
  Handedness hand = Handedness::kLeft;
  std::array<Eigen::Vector3d, kRigJointCount> bind_joints;  // joint positions, mm
  std::vector<Eigen::Vector3d> vertices;                     // [V] bind positions, mm
  std::vector<std::array<std::uint32_t, 3>> faces;           // [F] counter-clockwise outside
  std::vector<std::array<std::uint8_t, 4>> skin_joints;      // [V] rig joint indices
  std::vector<std::array<float, 4>> skin_weights;            // [V] sum 1
};

HandAsset load_hand_asset(const std::filesystem::path& glb, Handedness hand);
// The model's file for the side from the assets folder (core/assets.h).
HandAsset load_hand_asset(Handedness hand, HandMesh mesh = HandMesh::kWebXR);

}  // namespace hs
