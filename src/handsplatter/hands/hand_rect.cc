#include "handsplatter/hands/hand_rect.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "handsplatter/hands/palm_decode.h"

namespace hs::hands {

namespace {
// detections_to_rects options in palm_detection_detection_to_roi.pbtxt.
constexpr int kRotationStartKeypoint = 0;  // centre of the wrist
constexpr int kRotationEndKeypoint = 2;    // MCP of the middle finger
constexpr float kRotationTargetAngle = std::numbers::pi_v<float> / 2;  // 90 degrees
}  // namespace

float normalize_radians(float angle) {
  constexpr float kPi = std::numbers::pi_v<float>;
  return angle - 2 * kPi * std::floor((angle - (-kPi)) / (2 * kPi));
}

NormalizedRect palm_rect(const PalmDetection& palm, int image_width, int image_height) {
  NormalizedRect rect;
  rect.x_center = palm.xmin + palm.width / 2;
  rect.y_center = palm.ymin + palm.height / 2;
  rect.width = palm.width;
  rect.height = palm.height;
  // The angle is measured in pixels, so a non-square image does not skew it.
  const Eigen::Vector2f& start = palm.keypoints[kRotationStartKeypoint];
  const Eigen::Vector2f& end = palm.keypoints[kRotationEndKeypoint];
  const float x0 = start.x() * image_width, y0 = start.y() * image_height;
  const float x1 = end.x() * image_width, y1 = end.y() * image_height;
  rect.rotation = normalize_radians(kRotationTargetAngle - std::atan2(-(y1 - y0), x1 - x0));
  return rect;
}

NormalizedRect transform_rect(const NormalizedRect& rect, const RectTransform& transform,
                              int image_width, int image_height) {
  NormalizedRect out = rect;
  const float width = rect.width, height = rect.height, rotation = rect.rotation;
  if (rotation == 0.f) {
    out.x_center += width * transform.shift_x;
    out.y_center += height * transform.shift_y;
  } else {
    // The shift is along the rect's rotated axes, in pixels, then normalised back.
    const float w = static_cast<float>(image_width), h = static_cast<float>(image_height);
    const float x_shift = (w * width * transform.shift_x * std::cos(rotation) -
                           h * height * transform.shift_y * std::sin(rotation)) / w;
    const float y_shift = (w * width * transform.shift_x * std::sin(rotation) +
                           h * height * transform.shift_y * std::cos(rotation)) / h;
    out.x_center += x_shift;
    out.y_center += y_shift;
  }
  float new_width = width, new_height = height;
  if (transform.square_long) {
    const float long_side = std::max(width * image_width, height * image_height);
    new_width = long_side / image_width;
    new_height = long_side / image_height;
  }
  out.width = new_width * transform.scale_x;
  out.height = new_height * transform.scale_y;
  return out;
}

NormalizedRect hand_rect_from_palm(const PalmDetection& palm, int image_width, int image_height) {
  return transform_rect(palm_rect(palm, image_width, image_height), kPalmToHandTransform,
                        image_width, image_height);
}

float rect_iou(const NormalizedRect& a, const NormalizedRect& b) {
  const float ax0 = a.x_center - a.width / 2, ay0 = a.y_center - a.height / 2;
  const float bx0 = b.x_center - b.width / 2, by0 = b.y_center - b.height / 2;
  const float ix = std::min(ax0 + a.width, bx0 + b.width) - std::max(ax0, bx0);
  const float iy = std::min(ay0 + a.height, by0 + b.height) - std::max(ay0, by0);
  if (!(ix > 0.f) || !(iy > 0.f)) return 0.f;
  const float intersection = ix * iy;
  const float union_area = a.width * a.height + b.width * b.height - intersection;
  return union_area > 0.f ? intersection / union_area : 0.f;
}

std::vector<std::size_t> associate_rects(const std::vector<NormalizedRect>& rects,
                                         float min_similarity_threshold) {
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < rects.size(); ++i) {
    std::erase_if(kept, [&](std::size_t earlier) {
      return rect_iou(rects[i], rects[earlier]) > min_similarity_threshold;
    });
    kept.push_back(i);
  }
  return kept;
}

NormalizedRect rect_from_landmarks(const std::array<Eigen::Vector2d, 21>& px, int width,
                                          int height) {
  constexpr std::array<int, 12> kSubset = {0, 1, 2, 3, 5, 6, 9, 10, 13, 14, 17, 18};
  const Eigen::Vector2d wrist = px[0];
  const Eigen::Vector2d top = ((px[5] + px[13]) / 2 + px[9]) / 2;
  // Target angle 90 degrees: the wrist -> fingers vector points up in the crop.
  const double rotation = normalize_radians(static_cast<float>(
      std::numbers::pi / 2 - std::atan2(-(top.y() - wrist.y()), top.x() - wrist.x())));
  double min_x = std::numeric_limits<double>::max(), max_x = -min_x;
  double min_y = min_x, max_y = -min_x;
  for (int i : kSubset) {
    min_x = std::min(min_x, px[i].x());
    max_x = std::max(max_x, px[i].x());
    min_y = std::min(min_y, px[i].y());
    max_y = std::max(max_y, px[i].y());
  }
  const Eigen::Vector2d centre((min_x + max_x) / 2, (min_y + max_y) / 2);
  // Bounds in the rect's own rotated frame.
  const double c = std::cos(-rotation), s = std::sin(-rotation);
  double lo_x = std::numeric_limits<double>::max(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
  for (int i : kSubset) {
    const Eigen::Vector2d d = px[i] - centre;
    const double x = d.x() * c - d.y() * s;
    const double y = d.x() * s + d.y() * c;
    lo_x = std::min(lo_x, x);
    hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y);
    hi_y = std::max(hi_y, y);
  }
  const double mid_x = (lo_x + hi_x) / 2, mid_y = (lo_y + hi_y) / 2;
  NormalizedRect rect;
  rect.x_center = static_cast<float>(
      (mid_x * std::cos(rotation) - mid_y * std::sin(rotation) + centre.x()) / width);
  rect.y_center = static_cast<float>(
      (mid_x * std::sin(rotation) + mid_y * std::cos(rotation) + centre.y()) / height);
  rect.width = static_cast<float>((hi_x - lo_x) / width);
  rect.height = static_cast<float>((hi_y - lo_y) / height);
  rect.rotation = static_cast<float>(rotation);
  return transform_rect(rect, RectTransform{2.0f, 2.0f, 0.f, -0.1f, true}, width,
                               height);
}

}  // namespace hs::hands
