// The WebXR generic hand (left.glb / right.glb) as plain arrays: bind-pose joints, the skinned
// mesh with its own weights, welded so that subdivision sees one connected surface.
//
// Units: millimetres (the file's metres x 1000), in the file's own (armature) frame.
// Joint order is the WebXR XRHand order (see RigJoint); the two files list their skin joints in
// different orders, so joints are matched by node name, never by position in the skin.
//
//   HandAsset left = load_hand_asset(Handedness::kLeft);  // or (path to a .glb, side)
//
// A file that is not a skinned hand of this layout is an hs::Error naming the file and the part
// (accessor, joint, attribute) that is wrong.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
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

struct HandAsset {
  Handedness hand = Handedness::kLeft;
  std::array<Eigen::Vector3d, kRigJointCount> bind_joints;  // joint positions, mm
  std::vector<Eigen::Vector3d> vertices;                     // [V] bind positions, mm
  std::vector<std::array<std::uint32_t, 3>> faces;           // [F] counter-clockwise outside
  std::vector<std::array<std::uint8_t, 4>> skin_joints;      // [V] rig joint indices
  std::vector<std::array<float, 4>> skin_weights;            // [V] sum 1
};

HandAsset load_hand_asset(const std::filesystem::path& glb, Handedness hand);
// The side's own file from the assets folder (core/assets.h): left.glb or right.glb.
HandAsset load_hand_asset(Handedness hand);

}  // namespace hs
