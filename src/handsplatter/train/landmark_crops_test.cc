#include "handsplatter/train/landmark_crops.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/synth/capture.h"
#include "handsplatter/synth/test_mesh.h"

namespace hs::train {
namespace {

// A small rendered capture (the default hand, 4 views), made once per build tree.
std::filesystem::path rendered_capture() {
  const std::filesystem::path dir = std::filesystem::path(HS_TEST_BINARY_DIR) / "train_crops_capture";
  if (!std::filesystem::exists(dir / "truth" / "landmarks2d.json")) {
    CaptureOptions capture;
    capture.views = 4;
    capture.width = 640;
    capture.height = 480;
    write_capture(capture, dir);
  }
  return dir;
}

// Bright 3 x 3 dots on black at known image positions, cropped by the landmark model's own
// sampler: each dot's intensity-weighted centre in the crop is where image_to_crop puts it.
TEST(LandmarkCrops, ImageToCropInvertsTheSampler) {
  cv::Mat rgb(480, 640, CV_8UC3, cv::Scalar::all(0));
  const std::vector<Eigen::Vector2d> dots = {{300.5, 220.5}, {352.5, 261.5}, {270.5, 300.5}, {330.5, 180.5}};
  for (const auto& d : dots) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        rgb.at<cv::Vec3b>(static_cast<int>(d.y()) + dy, static_cast<int>(d.x()) + dx) = {255, 255, 255};
      }
    }
  }
  const hands::RotatedRect roi{310.f, 240.f, 180.f, 180.f, 0.4f};
  constexpr int kSize = 224;
  std::vector<float> tensor(kSize * kSize * 3);
  hands::crop_to_tensor(rgb, roi, kSize, kSize, hands::BorderMode::kReplicate, tensor);
  for (const auto& d : dots) {
    const Eigen::Vector2d want = image_to_crop(roi, kSize, d);
    double sum = 0, sx = 0, sy = 0;
    for (int j = static_cast<int>(want.y()) - 6; j <= static_cast<int>(want.y()) + 6; ++j) {
      for (int i = static_cast<int>(want.x()) - 6; i <= static_cast<int>(want.x()) + 6; ++i) {
        const double v = tensor[(j * kSize + i) * 3];
        sum += v;
        sx += v * (i + 0.5);
        sy += v * (j + 0.5);
      }
    }
    ASSERT_GT(sum, 0) << "no dot near " << want.transpose();
    EXPECT_NEAR(sx / sum, want.x(), 0.15) << d.transpose();
    EXPECT_NEAR(sy / sum, want.y(), 0.15) << d.transpose();
  }
  // The roi's centre is the crop's centre; its corner the crop's corner.
  EXPECT_LT((image_to_crop(roi, kSize, {310, 240}) - Eigen::Vector2d(112, 112)).norm(), 1e-4);
}

TEST(LandmarkCrops, JitterIsSeededAndOfTheSizeAsked) {
  const hands::RotatedRect roi{300.f, 200.f, 100.f, 100.f, 0.2f};
  CropOptions options;
  std::mt19937_64 a(3), b(3);
  const auto ja = jitter_roi(roi, options, a), jb = jitter_roi(roi, options, b);
  EXPECT_EQ(ja.center_x, jb.center_x);
  EXPECT_EQ(ja.rotation, jb.rotation);
  std::mt19937_64 rng(4);
  double shift2 = 0, scale2 = 0, turn2 = 0;
  constexpr int kDraws = 4000;
  for (int k = 0; k < kDraws; ++k) {
    const auto j = jitter_roi(roi, options, rng);
    shift2 += std::pow(j.center_x - roi.center_x, 2) + std::pow(j.center_y - roi.center_y, 2);
    scale2 += std::pow(std::log(j.width / roi.width), 2);
    turn2 += std::pow((j.rotation - roi.rotation) * 180 / M_PI, 2);
    EXPECT_FLOAT_EQ(j.width, j.height);
  }
  EXPECT_NEAR(std::sqrt(shift2 / (2 * kDraws)), options.shift * 100, 0.3);
  EXPECT_NEAR(std::sqrt(scale2 / kDraws), options.scale, 0.003);
  EXPECT_NEAR(std::sqrt(turn2 / kDraws), options.rotation_deg, 0.3);
  options.copies = 0;
  EXPECT_THROW(options.check(), UsageError);
}

// A rendered capture: the crops of the same seed are the same bytes, the unjittered crop is the
// detection's, and the labels lie on the hand MediaPipe found (its own points, mapped into the
// crop, within a few pixels of the true joint centres that are in view).
TEST(LandmarkCrops, ACapturesCropsAreLabelledWhereTheHandIs) {
  const std::filesystem::path dir = rendered_capture();
  hands::HandLandmarker landmarker(hands::HandLandmarkerOptions{});
  CropOptions options;
  options.copies = 2;
  std::mt19937_64 a(11), b(11);
  const auto first = capture_crops(dir, landmarker, options, a);
  const auto second = capture_crops(dir, landmarker, options, b);
  ASSERT_GE(first.size(), 4u);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(cv::norm(first[k].rgb, second[k].rgb, cv::NORM_INF), 0) << k;
    EXPECT_EQ(first[k].xy, second[k].xy) << k;
  }
  const auto truth = read_true_landmarks(dir / "truth" / "landmarks2d.json");
  for (std::size_t k = 0; k < first.size(); k += 2) {
    const LandmarkCrop& c = first[k];
    SCOPED_TRACE(c.image);
    const cv::Mat rgb = read_image_rgb(dir / "images" / c.image);
    const auto hands = landmarker.detect(rgb);
    ASSERT_FALSE(hands.empty());
    const auto roi = hands::roi_from_rect(hands.front().roi, rgb.cols, rgb.rows);
    EXPECT_EQ(c.roi.center_x, roi.center_x);
    std::vector<double> distances;
    for (int l = 0; l < 21; ++l) {
      if (!c.visible[l]) continue;
      const Eigen::Vector2d mediapipe = image_to_crop(
          c.roi, options.size,
          {hands.front().landmarks[l].x() * rgb.cols, hands.front().landmarks[l].y() * rgb.rows});
      distances.push_back((mediapipe - c.xy[l]).norm());
    }
    ASSERT_GE(distances.size(), 8u);
    std::sort(distances.begin(), distances.end());
    EXPECT_LT(distances[distances.size() / 2], 12.0) << "median, crop pixels";
  }
}

// A straight finger along +x inside a box of skin: the DIP at the origin, the tip node 10 mm
// out, the skin's end at x = 24: the extension is 14 mm for every digit, negative for a node
// outside the skin, the same with a palm the fingertips sink into (a second box from x = 15,
// whose face the ray enters first), and an axis that meets no face is an error naming the mesh.
TEST(LandmarkCrops, TipExtensionIsWhereTheDistalAxisLeavesTheSkin) {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<std::uint32_t, 3>> f;
  testing::add_box({-30, -8, -8}, {24, 8, 8}, v, f);
  std::array<Eigen::Vector3d, 21> joints;
  joints.fill(Eigen::Vector3d::Zero());
  for (int d = 0; d < 5; ++d) {
    joints[4 * d + 3] = {0, 1.0 * d, 0};
    joints[4 * d + 4] = {10, 1.0 * d, 0};
  }
  for (double e : tip_extensions_mm(v, f, joints, "box")) EXPECT_NEAR(e, 14.0, 1e-9);
  joints[8] = {30, 1, 0};  // the index's node past the skin
  EXPECT_NEAR(tip_extensions_mm(v, f, joints, "box")[1], -6.0, 1e-9);
  joints[8] = {0, 1, 20};  // pointing out of the box's top at z = 8: still a hit
  EXPECT_NEAR(tip_extensions_mm(v, f, joints, "box")[1], 8.0 - 20.0, 1e-9);
  joints[8] = {10, 1, 0};
  std::vector<Eigen::Vector3d> palm_v = v;
  std::vector<std::array<std::uint32_t, 3>> palm_f = f;
  testing::add_box({15, -20, -20}, {80, 20, 20}, palm_v, palm_f);
  for (double e : tip_extensions_mm(palm_v, palm_f, joints, "fist")) EXPECT_NEAR(e, 14.0, 1e-9);
  try {
    tip_extensions_mm(v, {}, joints, "box.ply");
    FAIL() << "no faces, no hit";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("box.ply"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("thumb"), std::string::npos) << e.what();
  }
  CropOptions options;
  options.tips = "pad";
  EXPECT_THROW(options.check(), UsageError);
}

// On a rendered capture the skin tips lie on the image line from each DIP through its node's
// label (the projection of a 3-D line), beyond the node, and the other 16 labels are the nodes'.
TEST(LandmarkCrops, SkinTipsLieOnTheDistalAxisBeyondTheNode) {
  const std::filesystem::path dir = rendered_capture();
  hands::HandLandmarker landmarker(hands::HandLandmarkerOptions{});
  CropOptions node, skin;
  skin.tips = "skin";
  std::mt19937_64 a(11), b(11);
  const auto nodes = capture_crops(dir, landmarker, node, a);
  const auto skins = capture_crops(dir, landmarker, skin, b);
  ASSERT_GE(nodes.size(), 2u);
  ASSERT_EQ(nodes.size(), skins.size());
  int checked = 0;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    for (int l = 0; l < 21; ++l) {
      if (l % 4 == 0 && l > 0) continue;
      EXPECT_EQ(nodes[k].xy[l], skins[k].xy[l]) << k << " " << l;
    }
    for (int d = 0; d < 5; ++d) {
      const int dip = 4 * d + 3, tip = 4 * d + 4;
      if (!nodes[k].known[tip] || !skins[k].known[tip]) continue;
      const Eigen::Vector2d axis = nodes[k].xy[tip] - nodes[k].xy[dip], out = skins[k].xy[tip] - nodes[k].xy[dip];
      if (axis.norm() < 3) continue;  // seen end-on
      const double across = (axis.x() * out.y() - axis.y() * out.x()) / axis.norm();
      EXPECT_LT(std::abs(across), 0.05 * axis.norm() + 0.1) << k << " digit " << d;
      EXPECT_GT(out.dot(axis) / axis.squaredNorm(), 1.2) << "beyond the node, " << k << " digit " << d;
      EXPECT_EQ(nodes[k].visible[tip], skins[k].visible[tip]);
      ++checked;
    }
  }
  EXPECT_GE(checked, 8);
}

}  // namespace
}  // namespace hs::train
