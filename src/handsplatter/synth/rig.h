// A posable hand: the WebXR hand's skeleton turned into an anatomical kinematic chain, posed by
// joint angles and skinned with the file's own weights (linear blend skinning).
//
// Bones and angles (the ground truth every accuracy figure is measured against):
//   - A bone's axis runs from its joint to the next joint of its chain: finger metacarpal from
//     its base (rig "metacarpal" node) to the MCP, proximal phalanx MCP -> PIP, middle PIP -> DIP,
//     distal DIP -> tip; thumb metacarpal CMC -> MCP, proximal MCP -> IP, distal IP -> tip.
//   - Each joint has a frame fixed to its proximal bone: u the proximal axis, a the flexion axis
//     (perpendicular to u), p = a x u the direction flexion moves the distal bone toward.
//     Fingers: a = u x n with n the palmar normal, so flexion is toward the palm. Thumb MCP/IP:
//     one plane for both, spanned by the metacarpal and the direction from the thumb MCP to the
//     small finger's MCP, so flexion turns the thumb toward the palm and across it (the thumb
//     is pronated against the fingers), set by anatomy and not by the bind thumb's own bend
//     (goniometry/angles.h reads the same sign from the joints alone). Thumb CMC: the proximal "bone" is the index metacarpal (the intermetacarpal
//     angle), a the palm normal signed so that flexion moves the thumb across the palm (ulnar).
//   - The distal axis d decomposes exactly as d = cos(abd)(cos(flex) u + sin(flex) p) - sin(abd) a.
//     flex = 0 means the two axes are collinear; + is flexion, - hyperextension. At the hinge
//     joints (PIP, DIP, thumb MCP and IP) abd is held at 0, so flex is the full 3-D angle
//     between the bone axes, signed. Abduction (finger MCP, thumb CMC) is signed so that + spreads
//     the finger away from the middle finger (middle finger: + radial), and + at the thumb CMC is
//     palmar abduction (out of the palm plane, toward the palm's side).
//   - The bind pose is not straight: its angles are whatever it measures (bind_angles()); posing
//     rotates each distal chain about its joint by the difference.
// Units: millimetres, in the rig (armature) frame; angles in degrees at the interface.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "handsplatter/synth/anatomy.h"
#include "handsplatter/synth/hand_asset.h"

namespace hs {

// Joint slots per finger: thumb {CMC, MCP, IP}, the others {MCP, PIP, DIP}.
constexpr int kJointsPerFinger = 3;
std::string_view joint_slot_name(Finger finger, int slot);  // "CMC" "MCP" "IP" / "MCP" "PIP" "DIP"

struct JointAngles {
  std::array<std::array<double, kJointsPerFinger>, kFingerCount> flexion{};  // degrees
  std::array<double, kFingerCount> abduction{};  // degrees: thumb CMC, finger MCPs
};

// Subject variation, applied to the bind pose before anything else.
// Bone lengths, girths and palm shape (synth/anatomy.h) first: each bone's segment of skin is
// stretched along its axis by the bone's length factor and about it by its girth, the palm across
// (width) and through (thickness) about the wrist, every distal joint carried along, and a vertex
// moved by the blend of its bones' moves with its own skin weights, so the skin stays whole
// across the joints. Then the whole hand is scaled about the wrist joint.
struct SubjectShape {
  double scale = 1.0;  // uniform, about the wrist joint
  HandAnatomy anatomy;
};

struct PosedHand {
  std::array<Eigen::Vector3d, kRigJointCount> joints;            // mm, rig frame
  std::array<Eigen::Isometry3d, kRigJointCount> posed_from_bind;  // of each node's segment
  std::vector<Eigen::Vector3d> vertices;                          // skinned, [V] of the model
};

class HandRig {
 public:
  HandRig(const HandAsset& model, const SubjectShape& shape);

  // The shaped bind pose (joints, mesh, weights).
  const HandAsset& bind() const { return bind_; }
  const SubjectShape& shape() const { return shape_; }
  // Unit palmar normal and radial direction (small MCP -> index MCP) of the bind hand.
  const Eigen::Vector3d& palmar_normal() const { return palmar_; }
  const Eigen::Vector3d& radial_direction() const { return radial_; }

  JointAngles bind_angles() const;
  PosedHand pose(const JointAngles& angles) const;
  // The ground truth: angles measured from a posed skeleton (joint positions for the axes, the
  // proximal bones' posed rotations for the flexion axes).
  JointAngles measure(const PosedHand& posed) const;

 private:
  struct JointFrame {
    int pivot = 0;                 // rig joint the distal bone rotates about
    int proximal_from = 0, proximal_to = 0;  // proximal bone axis
    int proximal_node = 0;         // node whose segment carries the proximal bone
    int distal_node = 0;           // node whose segment is the distal bone
    int distal_to = 0;             // distal axis runs pivot -> distal_to
    Eigen::Vector3d u, a, p;       // bind frame
    double abduction_sign = 1;     // maps the frame's angle to the documented sign
    bool hinge = true;
  };
  JointFrame& frame(Finger finger, int slot) { return frames_[static_cast<int>(finger)][slot]; }
  const JointFrame& frame(Finger finger, int slot) const {
    return frames_[static_cast<int>(finger)][slot];
  }
  // (flex, abd) in radians of distal axis d in a frame (u, a, p), before abduction_sign.
  static Eigen::Vector2d decompose(const Eigen::Vector3d& d, const Eigen::Vector3d& u,
                                   const Eigen::Vector3d& a, const Eigen::Vector3d& p);

  HandAsset bind_;
  SubjectShape shape_;
  Eigen::Vector3d palmar_, radial_;
  std::array<std::array<JointFrame, kJointsPerFinger>, kFingerCount> frames_;
};

}  // namespace hs
