// Hand masks prompted by a view's 21 landmarks (SAM-2's weights cannot be had here).
//
// The landmark skeleton seeds GrabCut (OpenCV): thin lines along the bones and the palm polygon
// are certain hand; a band around them as wide as a finger is probably hand; everything farther
// than `margin` palm lengths from the skeleton is certain background. GrabCut then fits colour
// models of hand and background and cuts along the image's edges. The result keeps only the
// pieces connected to the skeleton, with holes filled.
//
// Scale comes from the landmarks themselves (the palm length, wrist to middle MCP), so the same
// options work at any image size or distance.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>

#include "handsplatter/core/describe.h"

namespace hs {

struct LandmarkGrabCutOptions {
  // Defaults chosen by bench/segment_bench.cc (BENCHMARKS.md): a band about as wide as a finger
  // and a tight background margin, because a wooden table's colours overlap skin's and GrabCut
  // alone then fills the gaps between the fingers; 320 px is as good as 640 and 9x faster.
  double sure_width = 0.10;      // bone line width, in palm lengths, that is certainly hand
  double probable_width = 0.25;  // band width, in palm lengths, that is probably hand
  double margin = 0.35;          // beyond this distance (palm lengths) it is certainly background
  int iterations = 3;
  int max_side = 320;            // GrabCut runs on the hand's region scaled to at most this
  void check() const;
};
HS_DESCRIBE(LandmarkGrabCutOptions, sure_width, probable_width, margin, iterations, max_side)

// rgb: CV_8UC3. landmarks: 21 points in pixels (corner-origin). Returns CV_8UC1, 255 = hand.
cv::Mat segment_hand(const cv::Mat& rgb, const std::array<Eigen::Vector2d, 21>& landmarks,
                     const LandmarkGrabCutOptions& options);

// The bones of MediaPipe's skeleton as landmark index pairs (with the palm's cross links).
const std::array<std::array<int, 2>, 23>& hand_skeleton_edges();

}  // namespace hs
