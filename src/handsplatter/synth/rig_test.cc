#include "handsplatter/synth/rig.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "handsplatter/core/error.h"
#include "handsplatter/goniometry/angles.h"
#include "handsplatter/synth/capture.h"
#include "handsplatter/synth/pose.h"

namespace hs {
namespace {

JointAngles random_angles(std::mt19937& rng) {
  std::uniform_real_distribution<double> flex(-20.0, 95.0), abd(-15.0, 15.0);
  JointAngles a;
  for (int f = 0; f < kFingerCount; ++f) {
    for (int s = 0; s < kJointsPerFinger; ++s) a.flexion[f][s] = flex(rng);
    a.abduction[f] = abd(rng);
  }
  return a;
}

constexpr std::array<HandMesh, 2> kModels = {HandMesh::kWebXR, HandMesh::kMakeHuman};
constexpr std::array<Handedness, 2> kHands = {Handedness::kLeft, Handedness::kRight};

std::string label(HandMesh model, Handedness hand) {
  return std::string(hand_mesh_name(model)) + " " + std::string(handedness_name(hand));
}

// The posed skeleton as the 21 points a capture's truth/joints3d.json holds.
HandLandmarks3 points21(const PosedHand& posed) {
  HandLandmarks3 p;
  for (int l = 0; l < kNumLandmarks; ++l) p[l] = posed.joints[rig_joint_of_landmark(l)];
  return p;
}

// Distance from point x to the segment a-b.
double segment_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - x).norm();
}

TEST(HandAsset, LoadsBothHandsOfBothModelsWithWeightsThatSumToOne) {
  for (HandMesh model : kModels) {
    for (Handedness hand : kHands) {
      SCOPED_TRACE(label(model, hand));
      const HandAsset asset = load_hand_asset(hand, model);
      EXPECT_GT(asset.vertices.size(), 500u);
      EXPECT_GT(asset.faces.size(), 1000u);
      ASSERT_EQ(asset.skin_weights.size(), asset.vertices.size());
      for (const auto& w : asset.skin_weights) EXPECT_NEAR(w[0] + w[1] + w[2] + w[3], 1.0, 1e-5);
      // Wrist to middle fingertip of an adult hand: 150-220 mm.
      const double length = (asset.bind_joints[14] - asset.bind_joints[0]).norm();
      EXPECT_GT(length, 150.0);
      EXPECT_LT(length, 220.0);
    }
  }
}

TEST(HandMesh, NamesReadBack) {
  for (HandMesh model : kModels) EXPECT_EQ(hand_mesh_from_name(hand_mesh_name(model)), model);
  EXPECT_FALSE(hand_mesh_from_name("WebXR").has_value());
}

TEST(HandRig, TheThumbFlexesTowardThePalmOnBothModels) {
  // Anatomy, not the bind pose: a composite fist lays the thumb's tip on the index or middle
  // finger's middle phalanx (within 35 mm of it: a tip resting on the finger's skin sits a
  // finger's thickness from its bone line), and the resting hand's flexed thumb is nearer the
  // palm's centre than the extended hand's straight one.
  for (HandMesh model : kModels) {
    for (Handedness hand : kHands) {
      SCOPED_TRACE(label(model, hand));
      const HandRig rig(load_hand_asset(hand, model), SubjectShape{});
      const JointAngles bind = rig.bind_angles();
      const HandLandmarks3 fist = points21(rig.pose(named_pose("fist", bind)));
      const double to_index = segment_distance(fist[4], fist[6], fist[7]);
      const double to_middle = segment_distance(fist[4], fist[10], fist[11]);
      EXPECT_LT(std::min(to_index, to_middle), 35.0) << to_index << " " << to_middle;
      const HandLandmarks3 rest = points21(rig.pose(named_pose("rest", bind)));
      const HandLandmarks3 extended = points21(rig.pose(named_pose("extended", bind)));
      EXPECT_LT((rest[4] - palm_centre(rest)).norm(), (extended[4] - palm_centre(extended)).norm() - 2.0);
      // And each flexion on its own moves the tip toward the palm.
      for (int slot : {1, 2}) {
        JointAngles bent = named_pose("extended", bind);
        bent.flexion[0][slot] = 40;
        const HandLandmarks3 b = points21(rig.pose(bent));
        EXPECT_LT((b[4] - palm_centre(b)).norm(), (extended[4] - palm_centre(extended)).norm() - 2.0)
            << joint_slot_name(Finger::kThumb, slot);
      }
    }
  }
}

TEST(HandRig, TheAngleCodeReadsTheRequestedAnglesFromBothModelsJoints) {
  // The truth every figure is scored against, recomputed from the 3-D joints alone by the
  // angle code that measures the photos: one definition for both. Every clinical pose and
  // random ones, both models, both hands, the model's and a random adult's proportions.
  std::vector<std::string> poses = {"extended", "rest", "fist", "hook", "tabletop", "claw",
                                    "isolated", "opposition", "hyperextended"};
  for (int k = 0; k < 6; ++k) poses.push_back("random");
  for (HandMesh model : kModels) {
    // Finger MCPs: the 21 points hold no metacarpal, so the angle code reads the MCP against
    // the wrist -> MCP line (goniometry/angles.h); the truth is against the model's own
    // metacarpal. The difference is the model's: about -3.5 degrees on the WebXR hand, -10 to
    // -14 on MakeHuman's (its metacarpals are longer and start off that line). It is the same
    // in every pose, so it is held to its own mean here and reported in BENCHMARKS.md.
    std::array<std::vector<double>, kFingerCount> mcp_offsets;
    for (Handedness hand : kHands) {
      for (bool random_anatomy : {false, true}) {
        SCOPED_TRACE(label(model, hand) + (random_anatomy ? " random anatomy" : ""));
        SubjectShape shape;
        if (random_anatomy) shape.anatomy = resolve_anatomy("random", 11);
        const HandRig rig(load_hand_asset(hand, model), shape);
        for (std::size_t i = 0; i < poses.size(); ++i) {
          const JointAngles asked = pose_family(poses[i], 100 + i, 5.0, rig.bind_angles());
          const PosedHand posed = rig.pose(asked);
          const JointAngles truth = rig.measure(posed);
          const HandLandmarks3 p = points21(posed);
          for (int fi = 0; fi < kFingerCount; ++fi) {
            const Finger f = static_cast<Finger>(fi);
            for (int slot = f == Finger::kThumb ? 1 : 0; slot < kJointsPerFinger; ++slot) {
              const std::string at = poses[i] + " " + std::string(finger_name(f)) + " " +
                                     std::string(joint_slot_name(f, slot));
              const Joint joint = *joint_from_name(joint_slot_name(f, slot));
              const auto read = joint_angle_deg(p, {f, joint}, AngleDefinition::kAnatomical, hand);
              ASSERT_TRUE(read.has_value()) << at;
              EXPECT_NEAR(truth.flexion[fi][slot], asked.flexion[fi][slot], 0.01) << at;
              if (f == Finger::kThumb) {
                EXPECT_NEAR(*read, truth.flexion[fi][slot], 1e-6) << at;
              } else if (slot == 0) {
                mcp_offsets[fi].push_back(*read - truth.flexion[fi][slot]);
              } else if (asked.flexion[fi][0] < 60) {
                // PIP and DIP about the proximal phalanx x palmar normal: exact for a finger in
                // its plane; abduction tilts it a little (a random pose's up to 15 degrees more
                // than the clinical ones'). Past 60 degrees of MCP flexion that axis nears the
                // palm normal and abduction moves it more.
                EXPECT_NEAR(*read, truth.flexion[fi][slot], poses[i] == "random" ? 2.5 : 1.0) << at;
              }
            }
          }
        }
      }
    }
    for (int fi = 1; fi < kFingerCount; ++fi) {
      const auto& v = mcp_offsets[fi];
      const double mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      std::printf("%s %s MCP: angle code - truth %.1f (%.1f to %.1f)\n",
                  std::string(hand_mesh_name(model)).c_str(),
                  std::string(finger_name(static_cast<Finger>(fi))).c_str(), mean, *lo, *hi);
      EXPECT_LT(mean, 0.0);
      EXPECT_GT(mean, -16.0);
      EXPECT_LT(*hi - *lo, 6.0) << finger_name(static_cast<Finger>(fi));
    }
  }
}

TEST(HandRig, AnglesSetOnTheRigMeasureBackWithinAHundredthOfADegree) {
  std::mt19937 rng(7);
  for (Handedness hand : {Handedness::kLeft, Handedness::kRight}) {
    const HandRig rig(load_hand_asset(hand), SubjectShape{});
    for (int trial = 0; trial < 20; ++trial) {
      const JointAngles set = random_angles(rng);
      const JointAngles got = rig.measure(rig.pose(set));
      for (int f = 0; f < kFingerCount; ++f) {
        for (int s = 0; s < kJointsPerFinger; ++s) {
          EXPECT_NEAR(got.flexion[f][s], set.flexion[f][s], 0.01) << f << " " << s;
        }
        EXPECT_NEAR(got.abduction[f], set.abduction[f], 0.01) << f;
      }
    }
  }
}

TEST(HandRig, HingeFlexionIsTheAngleBetweenTheBoneAxes) {
  // From joint positions alone, without the rig's frames: the unsigned angle between the posed
  // bone axes at a PIP must equal the flexion that was set.
  const HandRig rig(load_hand_asset(Handedness::kLeft), SubjectShape{});
  JointAngles set = rig.bind_angles();
  set.flexion[1][1] = 63.0;
  const PosedHand posed = rig.pose(set);
  const Eigen::Vector3d u = posed.joints[7] - posed.joints[6];
  const Eigen::Vector3d v = posed.joints[8] - posed.joints[7];
  const double angle = std::acos(u.normalized().dot(v.normalized())) * 180.0 / M_PI;
  EXPECT_NEAR(angle, 63.0, 1e-6);
  // And flexion bends toward the palm.
  EXPECT_GT((posed.joints[9] - posed.joints[7]).dot(rig.palmar_normal()),
            (rig.bind().bind_joints[9] - rig.bind().bind_joints[7]).dot(rig.palmar_normal()) - 1.0);
}

TEST(HandRig, BindAnglesReproduceTheBindPoseExceptHingeAbduction) {
  for (HandMesh model : kModels) {
    SCOPED_TRACE(hand_mesh_name(model));
    const HandRig rig(load_hand_asset(Handedness::kRight, model), SubjectShape{});
    const JointAngles bind = rig.bind_angles();
    const PosedHand posed = rig.pose(bind);
    // Finger metacarpals and the whole MCP chain up to the PIP keep their bind places: only the
    // hinge joints' few degrees of off-plane bind angle are straightened.
    for (int j : {0, 5, 6, 7, 10, 11, 12, 15, 16, 17, 20, 21, 22, 1, 2}) {
      EXPECT_LT((posed.joints[j] - rig.bind().bind_joints[j]).norm(), 1e-9) << j;
    }
    for (int j = 0; j < kRigJointCount; ++j) {
      // The thumb's hinge plane is anatomical, not its bind bend's: the WebXR thumb, bent 13
      // degrees backwards and sideways, is straightened into that plane, moving its IP and tip
      // by up to 9 mm.
      const double most = j == 3 || j == 4 ? 10.0 : 3.0;
      EXPECT_LT((posed.joints[j] - rig.bind().bind_joints[j]).norm(), most) << j;
    }
  }
}

TEST(HandRig, SubjectShapeScalesBonesAsAskedOnBothModels) {
  for (HandMesh model : kModels) {
    SCOPED_TRACE(hand_mesh_name(model));
    const HandAsset asset = load_hand_asset(Handedness::kLeft, model);
    SubjectShape shape;
    shape.scale = 1.1;
    shape.anatomy.bone_length[2][1] = 0.9;  // middle proximal phalanx
    shape.anatomy.bone_length[2][0] = 1.2;  // middle metacarpal
    shape.anatomy.bone_length[0][2] = 0.8;  // thumb distal
    const HandRig plain(asset, SubjectShape{});
    const HandRig shaped(asset, shape);
    const auto bone = [](const HandRig& rig, int a, int b) {
      return (rig.bind().bind_joints[b] - rig.bind().bind_joints[a]).norm();
    };
    EXPECT_NEAR(bone(shaped, 11, 12), bone(plain, 11, 12) * 1.1 * 0.9, 1e-9);
    EXPECT_NEAR(bone(shaped, 10, 11), bone(plain, 10, 11) * 1.1 * 1.2, 1e-9);
    EXPECT_NEAR(bone(shaped, 12, 13), bone(plain, 12, 13) * 1.1, 1e-9);
    EXPECT_NEAR(bone(shaped, 3, 4), bone(plain, 3, 4) * 1.1 * 0.8, 1e-9);
    EXPECT_NEAR(bone(shaped, 6, 7), bone(plain, 6, 7) * 1.1, 1e-9);
    // The posed skeleton keeps the new lengths, and the angles still measure back.
    JointAngles a = shaped.bind_angles();
    a.flexion[2] = {40, 60, 30};
    const PosedHand posed = shaped.pose(a);
    EXPECT_NEAR((posed.joints[12] - posed.joints[11]).norm(), bone(plain, 11, 12) * 1.1 * 0.9, 1e-9);
    EXPECT_NEAR(shaped.measure(posed).flexion[2][1], 60.0, 0.01);
  }
}

TEST(HandRig, PrintsTheBindAnglesForTheRecord) {
  for (Handedness hand : {Handedness::kLeft, Handedness::kRight}) {
    const HandRig rig(load_hand_asset(hand), SubjectShape{});
    const JointAngles bind = rig.bind_angles();
    for (int f = 0; f < kFingerCount; ++f) {
      std::printf("%s %s: %.2f %.2f %.2f abd %.2f\n", std::string(handedness_name(hand)).c_str(),
                  std::string(finger_name(static_cast<Finger>(f))).c_str(), bind.flexion[f][0],
                  bind.flexion[f][1], bind.flexion[f][2], bind.abduction[f]);
    }
  }
}

}  // namespace
}  // namespace hs
