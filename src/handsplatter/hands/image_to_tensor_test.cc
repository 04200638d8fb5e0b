#include "handsplatter/hands/image_to_tensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "handsplatter/core/error.h"

namespace hs::hands {
namespace {

cv::Mat random_image(int width, int height, unsigned seed) {
  cv::Mat image(height, width, CV_8UC3);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(0, 255);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < 3; ++c) image.at<cv::Vec3b>(y, x)[c] = static_cast<uchar>(value(rng));
    }
  }
  return image;
}

float at(const std::vector<float>& t, int width, int x, int y, int c) {
  return t[(static_cast<std::size_t>(y) * width + x) * 3 + c];
}

TEST(PadRoi, GrowsTheShortSideAndReportsTheLetterbox) {
  RotatedRect tall{50, 100, 100, 200, 0.f};
  const auto p = pad_roi(224, 224, tall);
  EXPECT_FLOAT_EQ(tall.width, 200.f);
  EXPECT_FLOAT_EQ(tall.height, 200.f);
  EXPECT_FLOAT_EQ(p[0], 0.25f);
  EXPECT_FLOAT_EQ(p[2], 0.25f);
  EXPECT_FLOAT_EQ(p[1], 0.f);
  RotatedRect square{0, 0, 10, 10, 0.f};
  const auto q = pad_roi(192, 192, square);
  for (float v : q) EXPECT_EQ(v, 0.f);
  RotatedRect empty{0, 0, 0, 10, 0.f};
  EXPECT_THROW(pad_roi(192, 192, empty), Error);
}

TEST(CropToTensor, WholeImageAtItsOwnSizeIsTheImage) {
  const cv::Mat image = random_image(20, 20, 1);
  std::vector<float> t(20 * 20 * 3);
  crop_to_tensor(image, whole_image_roi(20, 20), 20, 20, BorderMode::kZero, t);
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) {
      for (int c = 0; c < 3; ++c) {
        // Sample points land exactly on pixel centres: no interpolation at all.
        ASSERT_FLOAT_EQ(at(t, 20, x, y, c), image.at<cv::Vec3b>(y, x)[c] / 255.f);
      }
    }
  }
}

TEST(CropToTensor, QuarterTurnPermutesPixels) {
  const cv::Mat image = random_image(8, 8, 2);
  std::vector<float> t(8 * 8 * 3);
  RotatedRect roi = whole_image_roi(8, 8);
  roi.rotation = std::numbers::pi_v<float> / 2;
  crop_to_tensor(image, roi, 8, 8, BorderMode::kReplicate, t);
  // Output (i, j) samples the image at rect-local (i - 3.5, j - 3.5) turned clockwise by 90
  // degrees: image x = 7 - j, image y = i.
  for (int j = 0; j < 8; ++j) {
    for (int i = 0; i < 8; ++i) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(at(t, 8, i, j, c), image.at<cv::Vec3b>(i, 7 - j)[c] / 255.f, 1e-5)
            << i << ", " << j;
      }
    }
  }
}

TEST(CropToTensor, BilinearReproducesALinearRampUnderAnyRotation) {
  // Red = x, green = y (in pixels): bilinear interpolation of a linear function is exact, so
  // each output sample must equal the ramp at its analytic image position.
  const int size = 200;
  cv::Mat image(size, size, CV_8UC3);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) image.at<cv::Vec3b>(y, x) = cv::Vec3b(x, y, 7);
  }
  const RotatedRect roi{100.f, 95.f, 80.f, 60.f, 0.6f};
  const int w = 32, h = 24;
  std::vector<float> t(w * h * 3);
  crop_to_tensor(image, roi, w, h, BorderMode::kZero, t);
  const float c = std::cos(roi.rotation), s = std::sin(roi.rotation);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const float lx = ((i + 0.5f) / w - 0.5f) * roi.width;
      const float ly = ((j + 0.5f) / h - 0.5f) * roi.height;
      const float px = c * lx - s * ly + roi.center_x, py = s * lx + c * ly + roi.center_y;
      // The ramp value of pixel column x is x, sampled at centre x + 0.5.
      // Tolerance: float rounding of positions near 200 (about 1e-5 px) and of the /255 scaling.
      ASSERT_NEAR(at(t, w, i, j, 0) * 255.f, px - 0.5f, 2e-3) << i << ", " << j;
      ASSERT_NEAR(at(t, w, i, j, 1) * 255.f, py - 0.5f, 2e-3);
      ASSERT_NEAR(at(t, w, i, j, 2) * 255.f, 7.f, 1e-3);
    }
  }
}

TEST(CropToTensor, BorderModes) {
  cv::Mat image(4, 4, CV_8UC3, cv::Scalar(255, 128, 0));
  // A 4 x 4 image letterboxed into 8 x 8 as a 4 x 8 roi would be: here an 8 x 8 roi centred on
  // the image, so the outer two tensor pixels on each side fall outside.
  const RotatedRect roi{2.f, 2.f, 8.f, 8.f, 0.f};
  std::vector<float> zero(8 * 8 * 3), replicate(8 * 8 * 3);
  crop_to_tensor(image, roi, 8, 8, BorderMode::kZero, zero);
  crop_to_tensor(image, roi, 8, 8, BorderMode::kReplicate, replicate);
  EXPECT_EQ(at(zero, 8, 0, 0, 0), 0.f);
  EXPECT_EQ(at(zero, 8, 1, 4, 0), 0.f);
  EXPECT_FLOAT_EQ(at(zero, 8, 4, 4, 0), 1.f);
  EXPECT_FLOAT_EQ(at(replicate, 8, 0, 0, 0), 1.f);
  EXPECT_FLOAT_EQ(at(replicate, 8, 0, 0, 1), 128.f / 255.f);
  EXPECT_FLOAT_EQ(at(replicate, 8, 7, 7, 2), 0.f);
}

TEST(CropToTensor, RejectsBadInput) {
  const cv::Mat image = random_image(4, 4, 3);
  std::vector<float> t(4 * 4 * 3);
  EXPECT_THROW(crop_to_tensor(image, {2, 2, 4, 4, 0}, 4, 5, BorderMode::kZero, t), Error);
  EXPECT_THROW(crop_to_tensor(image, {2, 2, 0, 4, 0}, 4, 4, BorderMode::kZero, t), Error);
  EXPECT_THROW(crop_to_tensor(image, {NAN, 2, 4, 4, 0}, 4, 4, BorderMode::kZero, t), Error);
  EXPECT_THROW(crop_to_tensor(cv::Mat(4, 4, CV_8UC1), {2, 2, 4, 4, 0}, 4, 4, BorderMode::kZero, t),
               Error);
  // Far outside the image: replicate clamps safely instead of indexing out of bounds.
  EXPECT_NO_THROW(crop_to_tensor(image, {1e9f, -1e9f, 4, 4, 0}, 4, 4, BorderMode::kReplicate, t));
}

}  // namespace
}  // namespace hs::hands
