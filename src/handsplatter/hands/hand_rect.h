// The rotated hand rectangle: from a palm detection to the region the landmark model crops.
//
// MediaPipe's palm_detection_detection_to_roi.pbtxt (module hand_landmark) in two steps:
// DetectionsToRectsCalculator turns the palm box into a rect rotated so that the wrist (keypoint
// 0) -> middle-finger MCP (keypoint 2) vector points up, then RectTransformationCalculator
// shifts it towards the fingers, squares it on its long side and scales it to cover the hand.
// AssociationNormRectCalculator then drops rects that overlap a later one.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

namespace hs::hands {

struct PalmDetection;

// MediaPipe's NormalizedRect: centre and size normalised by the image width and height; rotation
// in radians, positive turning the rect's x axis towards the image's +y (clockwise on screen).
struct NormalizedRect {
  float x_center = 0.f;
  float y_center = 0.f;
  float width = 0.f;
  float height = 0.f;
  float rotation = 0.f;
};

// Wraps an angle into [-pi, pi) as MediaPipe's NormalizeRadians does.
float normalize_radians(float angle);

// DetectionsToRectsCalculator with rotation_vector_start_keypoint_index 0,
// rotation_vector_end_keypoint_index 2, rotation_vector_target_angle_degrees 90.
NormalizedRect palm_rect(const PalmDetection& palm, int image_width, int image_height);

// RectTransformationCalculatorOptions.
struct RectTransform {
  float scale_x = 1.f;
  float scale_y = 1.f;
  float shift_x = 0.f;  // in units of the rect's own width, along its rotated x axis
  float shift_y = 0.f;
  bool square_long = false;
};

// palm_detection_detection_to_roi.pbtxt: scale 2.6 x 2.6, shift_y -0.5, square_long.
inline constexpr RectTransform kPalmToHandTransform{2.6f, 2.6f, 0.f, -0.5f, true};

NormalizedRect transform_rect(const NormalizedRect& rect, const RectTransform& transform,
                              int image_width, int image_height);

// palm_rect then kPalmToHandTransform: the ROI the landmark model crops for this palm.
NormalizedRect hand_rect_from_palm(const PalmDetection& palm, int image_width, int image_height);

// hand_landmark_tracking_cpu.pbtxt: AssociationNormRectCalculator min_similarity_threshold.
inline constexpr float kHandRectSimilarityThreshold = 0.5f;

// AssociationNormRectCalculator on one input stream: each rect in turn removes the earlier ones
// whose axis-aligned IoU (rotation ignored, as MediaPipe does) exceeds the threshold, then joins
// the list's end. Returns the indices of the surviving rects in their output order.
std::vector<std::size_t> associate_rects(const std::vector<NormalizedRect>& rects,
                                         float min_similarity_threshold);

// Axis-aligned intersection over union of two rects' unrotated boxes.
float rect_iou(const NormalizedRect& a, const NormalizedRect& b);

// MediaPipe's tracking crop for the next video frame (hand_landmark_landmarks_to_roi.pbtxt):
// HandLandmarksToRectCalculator over the palm and proximal landmarks (0-3, 5, 6, 9, 10, 13, 14,
// 17, 18, the subset the tracking graph of the 2023 solution splits off), rotated so that wrist ->
// the mean of the index, middle and ring MCPs points up, then RectTransformationCalculator with
// scale 2.0 x 2.0, shift_y -0.1, square_long.
NormalizedRect rect_from_landmarks(const std::array<Eigen::Vector2d, 21>& pixels, int width,
                                   int height);

}  // namespace hs::hands
