// One view of a measurement drawn for a person to check it: the hand mask's outline, the
// landmarks MediaPipe found in this view, and the measured 3-D joints projected back into it as
// a skeleton. Where the skeleton leaves the hand, or sits away from MediaPipe's points, the
// angles built on it deserve doubt.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>

#include "handsplatter/goniometry/hand_model.h"

namespace hs {

struct ViewOverlay {
  cv::Mat image_rgb;  // CV_8UC3
  cv::Mat mask;       // CV_8UC1 of the image's size, or empty
  std::optional<std::array<Eigen::Vector2d, kNumLandmarks>> landmarks;  // pixels, when found
  std::array<std::optional<Eigen::Vector2d>, kNumLandmarks> joints;    // projected, pixels
  std::array<bool, kNumLandmarks> excluded{};                           // failed QC
};

// The drawing, cropped to the hand (mask, landmarks and joints with a margin of a fifth) and
// scaled down to at most `max_width` pixels wide. Colours: mask outline cyan,
// MediaPipe's landmarks yellow, the measured skeleton green, points that failed QC red.
cv::Mat draw_overlay(const ViewOverlay& view, int max_width);

}  // namespace hs
