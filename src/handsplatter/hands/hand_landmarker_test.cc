// The port against the official solution: the committed golden landmarks of the official
// @mediapipe/hands 0.4.1675469240 JavaScript solution (max 2 hands, static images) for
// MediaPipe's test photos (data/testdata/mediapipe/) and this module's own variants of them
// (testdata/: rotated, mirrored, two hands, no hand; see testdata/SOURCES.md).
#include "handsplatter/hands/hand_landmarker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "handsplatter/core/assets.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/core/parallel.h"
#include "handsplatter/core/testing/test_data.h"
#include "handsplatter/hands/hands_json.h"

namespace hs::hands {
namespace {

const std::string kPhotoDir = testdata::mediapipe("");
const std::string kOwnDir = std::string(HS_TEST_SOURCE_DIR) + "/src/handsplatter/hands/testdata/";

// The acceptance bounds in normalised image units: the mean over every landmark of a
// golden file, and the largest single landmark distance (x, y only: z is a relative depth).
// Why the port is not closer: the official solution runs both models on the GPU in float16
// (its handedness scores are float16 values) and the landmark model is steep in its crop: moving
// the crop by one image pixel moves hand_640x427's landmarks by 0.0036 on average (the "crop
// sensitivity" printed below), and float16 palm keypoints move the crop by about that much. The
// thumbs_up_1920x1280.png also carries gAMA and cHRM chunks that Chromium colour-manages and
// OpenCV ignores: decoded in the oracle's own browser its pixels differ by up to 9 levels in
// 12.5 % of the values, and fed those pixels the port lands 0.0006 (full) and 0.0009 (lite)
// from the oracle instead of 0.0019 and 0.0023; the JPEGs decode to identical pixels. The
// residual is no convention error: its mean over a hand's 21 landmarks is at most 2.2 pixels in
// x and y outside the ill-conditioned views below, of either sign from image to image, and under
// 0.4 pixel on the cleanest (a slip in the crop's pixel convention would shift them all one way).
constexpr double kMeanBound = 0.005;
constexpr double kMaxBound = 0.02;
// Not in the issue; set at about twice the largest difference measured on well-conditioned views
// (6.8 mm, 0.018) so that a regression in the world projection or the handedness decoding shows.
constexpr double kWorldMaxBound = 0.015;  // metres
// z (relative depth, typically 0.08-0.1 in size) agrees to at most 0.021 on the golden views; a
// wrong z scale (normalize_z 0.4, the crop width) would be off by several hundredths.
constexpr double kZMaxBound = 0.03;
constexpr float kHandednessScoreBound = 0.04f;

// Some views are ill-conditioned for the landmark model (edge-on hands, synth_B_view_001): there
// a sub-pixel change of the crop moves the landmarks by far more than the bound, so float16
// arithmetic in the official solution alone puts it out of reach. Such hands are recognised by
// perturbing the port's own crop by about what float16 palm keypoints perturb it (one image
// pixel along x and y, 0.005 rad, 0.5 % in size): when that alone moves the landmarks by more
// than twice the mean bound, the hand is held only to the same detection and handedness label,
// and its distances are printed. Measured sensitivities: 0.0007-0.0073 on the photos and most
// synthetic views; 0.0125 (full) and 0.016, 0.047 (lite) on synth_B_view_001 and _002, the
// side-on views, where the lite model's handedness score differs by 0.10 and its landmarks by
// 0.016 on average.
constexpr double kSensitivityLimit = 2 * kMeanBound;

double mean_distance(const Hand& a, const Hand& b) {
  double sum = 0;
  for (int i = 0; i < kNumLandmarks; ++i) {
    sum += (a.landmarks[i].head<2>() - b.landmarks[i].head<2>()).norm();
  }
  return sum / kNumLandmarks;
}

double crop_sensitivity(LandmarkModel& model, const cv::Mat& image, const Hand& hand) {
  std::vector<NormalizedRect> perturbed(4, hand.roi);
  perturbed[0].x_center += 1.f / image.cols;
  perturbed[1].y_center += 1.f / image.rows;
  perturbed[2].rotation += 0.005f;
  perturbed[3].width *= 1.005f;
  perturbed[3].height *= 1.005f;
  double worst = 0;
  for (const NormalizedRect& rect : perturbed) {
    const std::optional<Hand> moved = model.run(image, rect, /*min_presence=*/0.f);
    if (!moved) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, mean_distance(*moved, hand));
  }
  return worst;
}

struct Case {
  ModelComplexity complexity;
  std::string dir;
  std::string golden;
};

std::string case_name(const testing::TestParamInfo<Case>& info) {
  return std::string(info.param.complexity == ModelComplexity::kFull ? "full" : "lite") +
         (info.param.dir == kPhotoDir ? "_photos" : "_own");
}

class GoldenTest : public testing::TestWithParam<Case> {};

TEST_P(GoldenTest, SameHandsHandednessAndLandmarks) {
  const Case& c = GetParam();
  HS_SKIP_IF_ABSENT(c.dir + c.golden);
  const std::vector<ImageLandmarks> golden = read_landmarks_jsonl(c.dir + c.golden);
  ASSERT_FALSE(golden.empty());
  HandLandmarkerOptions options;
  options.complexity = c.complexity;
  options.max_hands = 2;
  HandLandmarker landmarker(options);
  LandmarkModel perturbation_model(
      nn::Model::load(asset_path(landmark_model_file(c.complexity))), thread_count());
  double total = 0;
  int count = 0;
  int ill_conditioned = 0;
  for (const ImageLandmarks& expected : golden) {
    SCOPED_TRACE(expected.image);
    HS_SKIP_IF_ABSENT(c.dir + expected.image);
    const cv::Mat image = read_image_rgb(c.dir + expected.image);
    ASSERT_EQ(image.cols, expected.width);
    ASSERT_EQ(image.rows, expected.height);
    const std::vector<Hand> hands = landmarker.detect(image);
    ASSERT_EQ(hands.size(), expected.hands.size());
    for (std::size_t h = 0; h < hands.size(); ++h) {
      const Hand& got = hands[h];
      const Hand& want = expected.hands[h];
      EXPECT_EQ(got.handedness.index, want.handedness.index);
      EXPECT_EQ(got.handedness.label, want.handedness.label);
      const double sensitivity = crop_sensitivity(perturbation_model, image, got);
      double sum = 0, worst = 0, world_worst = 0, z_worst = 0;
      for (int i = 0; i < kNumLandmarks; ++i) {
        const double d = (got.landmarks[i].head<2>() - want.landmarks[i].head<2>()).norm();
        sum += d;
        worst = std::max(worst, d);
        z_worst = std::max(z_worst, std::abs(static_cast<double>(got.landmarks[i].z()) -
                                             want.landmarks[i].z()));
        const Eigen::Vector3f world_error = got.world_landmarks[i] - want.world_landmarks[i];
        world_worst = std::max(world_worst, static_cast<double>(world_error.norm()));
      }
      const double mean = sum / kNumLandmarks;
      std::printf("%s hand %zu: landmark distance mean %.5f max %.5f; handedness %.4f vs %.4f; "
                  "world max %.4f m; crop sensitivity %.4f%s\n",
                  expected.image.c_str(), h, mean, worst, got.handedness.score,
                  want.handedness.score, world_worst, sensitivity,
                  sensitivity > kSensitivityLimit ? " (ill-conditioned)" : "");
      if (sensitivity > kSensitivityLimit) {
        ++ill_conditioned;
        continue;
      }
      total += sum;
      count += kNumLandmarks;
      EXPECT_LE(worst, kMaxBound);
      EXPECT_LE(world_worst, kWorldMaxBound);
      EXPECT_LE(z_worst, kZMaxBound);
      EXPECT_NEAR(got.handedness.score, want.handedness.score, kHandednessScoreBound);
    }
  }
  ASSERT_GT(count, 0);
  std::printf("%s: mean landmark distance over %d landmarks %.5f (%d ill-conditioned hands)\n",
              c.golden.c_str(), count, total / count, ill_conditioned);
  // The exemption is for the odd edge-on view, not a way around the bound.
  EXPECT_LE(4 * ill_conditioned, ill_conditioned + count / kNumLandmarks);
  EXPECT_LE(total / count, kMeanBound);
}

INSTANTIATE_TEST_SUITE_P(
    Oracle, GoldenTest,
    testing::Values(Case{ModelComplexity::kFull, kPhotoDir, "oracle_full.jsonl"},
                    Case{ModelComplexity::kLite, kPhotoDir, "oracle_lite.jsonl"},
                    Case{ModelComplexity::kFull, kOwnDir, "oracle_full.jsonl"},
                    Case{ModelComplexity::kLite, kOwnDir, "oracle_lite.jsonl"}),
    case_name);

TEST(HandLandmarkerOptions, ChecksRanges) {
  HandLandmarkerOptions options;
  EXPECT_NO_THROW(options.check());
  options.max_hands = 0;
  EXPECT_THROW(options.check(), UsageError);
  options = {};
  options.min_detection_confidence = 1.5f;
  EXPECT_THROW(options.check(), UsageError);
  options = {};
  options.min_presence_confidence = -0.1f;
  EXPECT_THROW(options.check(), UsageError);
  options = {};
  options.threads = -1;
  EXPECT_THROW(options.check(), UsageError);
}

TEST(HandLandmarker, MaxHandsLimitsTheCount) {
  HandLandmarkerOptions options;
  options.max_hands = 1;
  HandLandmarker landmarker(options);
  EXPECT_EQ(landmarker.detect(read_image_rgb(kOwnDir + "two_hands_1165x427.jpg")).size(), 1u);
}

TEST(HandLandmarker, TraceHoldsTheIntermediatesOfTheSameResult) {
  HandLandmarker landmarker(HandLandmarkerOptions{});
  const cv::Mat image = read_image_rgb(kOwnDir + "two_hands_1165x427.jpg");
  const std::vector<Hand> plain = landmarker.detect(image);
  HandTrace trace;
  const std::vector<Hand> traced = landmarker.detect(image, &trace);
  ASSERT_EQ(plain.size(), 2u);
  ASSERT_EQ(traced.size(), plain.size());
  for (std::size_t h = 0; h < plain.size(); ++h) {
    EXPECT_EQ(traced[h].landmarks, plain[h].landmarks);
  }
  EXPECT_EQ(trace.palm_input.size(), cv::Size(192, 192));
  EXPECT_EQ(trace.palm_input.type(), CV_32FC3);
  ASSERT_GE(trace.palms.size(), 2u);
  ASSERT_EQ(trace.rects.size(), 2u);  // max_hands
  ASSERT_EQ(trace.associated.size(), 2u);
  ASSERT_EQ(trace.crops.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(trace.crops[k].size(), cv::Size(224, 224));
    double low = 0, high = 0;
    cv::minMaxLoc(trace.crops[k].reshape(1), &low, &high);
    EXPECT_GE(low, 0.0);
    EXPECT_LE(high, 1.0);
    EXPECT_GT(high, low);
    const NormalizedRect& rect = trace.rects[trace.associated[k]];
    EXPECT_EQ(traced[k].roi.x_center, rect.x_center);
    EXPECT_EQ(traced[k].roi.rotation, rect.rotation);
  }
  // The letterbox rows of the 1165 x 427 image are zero in the palm input.
  EXPECT_EQ(trace.palm_input.at<cv::Vec3f>(0, 96), cv::Vec3f(0, 0, 0));
}

TEST(HandLandmarker, SwappedModelsAreNamedErrors) {
  const nn::Model palm = nn::Model::load(asset_path(palm_model_file(ModelComplexity::kLite)));
  const nn::Model landmark =
      nn::Model::load(asset_path(landmark_model_file(ModelComplexity::kLite)));
  try {
    HandLandmarker landmarker(HandLandmarkerOptions{}, landmark, palm);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(e.where().find("hand_landmark_lite.tflite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hs::hands
