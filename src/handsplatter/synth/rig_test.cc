#include "handsplatter/synth/rig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "handsplatter/core/error.h"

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

TEST(HandAsset, LoadsBothHandsWithWeightsThatSumToOne) {
  for (Handedness hand : {Handedness::kLeft, Handedness::kRight}) {
    const HandAsset asset = load_hand_asset(hand);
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

TEST(HandAsset, MissingFileIsAnError) {
  EXPECT_THROW(load_hand_asset("/nonexistent/hand.glb", Handedness::kLeft), Error);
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
  const HandRig rig(load_hand_asset(Handedness::kRight), SubjectShape{});
  const JointAngles bind = rig.bind_angles();
  const PosedHand posed = rig.pose(bind);
  // Finger metacarpals and the whole MCP chain up to the PIP keep their bind places: only the
  // hinge joints' few degrees of off-plane bind angle are straightened.
  for (int j : {0, 5, 6, 7, 10, 11, 12, 15, 16, 17, 20, 21, 22, 1, 2}) {
    EXPECT_LT((posed.joints[j] - rig.bind().bind_joints[j]).norm(), 1e-9) << j;
  }
  for (int j = 0; j < kRigJointCount; ++j) {
    EXPECT_LT((posed.joints[j] - rig.bind().bind_joints[j]).norm(), 3.0) << j;
  }
}

TEST(HandRig, SubjectShapeScalesBonesAsAsked) {
  const HandAsset asset = load_hand_asset(Handedness::kLeft);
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
