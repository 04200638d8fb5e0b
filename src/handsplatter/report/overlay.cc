#include "handsplatter/report/overlay.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

const cv::Scalar kMaskColour(0, 200, 255);
const cv::Scalar kLandmarkColour(255, 220, 0);
const cv::Scalar kSkeletonColour(40, 220, 40);
const cv::Scalar kExcludedColour(255, 40, 40);

cv::Point to_point(const Eigen::Vector2d& pixel, const cv::Rect& crop, double scale) {
  // Corner-origin coordinates into the crop, scaled, then the pixel they fall in.
  return {static_cast<int>(std::floor((pixel.x() - crop.x) * scale)),
          static_cast<int>(std::floor((pixel.y() - crop.y) * scale))};
}

// The hand's part of the view: the box around the mask, the landmarks and the joints, widened by
// a fifth on each side; the whole view when there is nothing to box.
cv::Rect hand_crop(const ViewOverlay& view) {
  cv::Rect box;
  auto add = [&](const cv::Rect& r) { box = box.empty() ? r : (box | r); };
  if (!view.mask.empty() && cv::countNonZero(view.mask) > 0) add(cv::boundingRect(view.mask));
  auto add_point = [&](const Eigen::Vector2d& p) {
    add(cv::Rect(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())), 1, 1));
  };
  if (view.landmarks) {
    for (const auto& p : *view.landmarks) add_point(p);
  }
  for (const auto& p : view.joints) {
    if (p) add_point(*p);
  }
  const cv::Rect whole(0, 0, view.image_rgb.cols, view.image_rgb.rows);
  if (box.empty()) return whole;
  const int mx = box.width / 5, my = box.height / 5;
  const cv::Rect widened(box.x - mx, box.y - my, box.width + 2 * mx, box.height + 2 * my);
  const cv::Rect crop = widened & whole;
  return crop.empty() ? whole : crop;
}

}  // namespace

cv::Mat draw_overlay(const ViewOverlay& view, int max_width) {
  if (view.image_rgb.empty() || view.image_rgb.type() != CV_8UC3 || max_width <= 0) {
    throw Error("an overlay needs an 8-bit RGB image and a positive width", "draw_overlay");
  }
  if (!view.mask.empty() &&
      (view.mask.size() != view.image_rgb.size() || view.mask.type() != CV_8UC1)) {
    throw Error("an overlay's mask must be 8-bit and of its image's size", "draw_overlay");
  }
  const cv::Rect crop = hand_crop(view);
  const double scale = std::min(1.0, static_cast<double>(max_width) / crop.width);
  cv::Mat canvas;
  cv::resize(view.image_rgb(crop), canvas, cv::Size(), scale, scale, cv::INTER_AREA);
  const int thick = std::max(1, static_cast<int>(std::lround(canvas.cols / 320.0)));

  if (!view.mask.empty()) {
    cv::Mat mask;
    cv::resize(view.mask(crop), mask, canvas.size(), 0, 0, cv::INTER_NEAREST);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(canvas, contours, -1, kMaskColour, thick, cv::LINE_AA);
  }
  if (view.landmarks) {
    for (const auto& p : *view.landmarks) {
      cv::circle(canvas, to_point(p, crop, scale), 2 * thick, kLandmarkColour, cv::FILLED, cv::LINE_AA);
    }
  }
  for (int l = 1; l < kNumLandmarks; ++l) {
    const int parent = proximal_landmark(l);
    if (!view.joints[l] || !view.joints[parent]) continue;
    const bool bad = view.excluded[l] || view.excluded[parent];
    cv::line(canvas, to_point(*view.joints[parent], crop, scale), to_point(*view.joints[l], crop, scale),
             bad ? kExcludedColour : kSkeletonColour, thick, cv::LINE_AA);
  }
  for (int l = 0; l < kNumLandmarks; ++l) {
    if (!view.joints[l]) continue;
    const cv::Point c = to_point(*view.joints[l], crop, scale);
    if (view.excluded[l]) {
      const int r = 3 * thick;
      cv::line(canvas, c - cv::Point(r, r), c + cv::Point(r, r), kExcludedColour, thick, cv::LINE_AA);
      cv::line(canvas, c - cv::Point(r, -r), c + cv::Point(r, -r), kExcludedColour, thick, cv::LINE_AA);
    } else {
      cv::circle(canvas, c, 2 * thick, kSkeletonColour, thick, cv::LINE_AA);
    }
  }
  return canvas;
}

}  // namespace hs
