#include "handsplatter/segment/landmark_grabcut.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "handsplatter/core/error.h"

namespace hs {

void LandmarkGrabCutOptions::check() const {
  if (!(sure_width > 0 && probable_width > sure_width)) {
    throw UsageError("the probable band must be wider than the sure band", "segmentation options");
  }
  if (!(margin > 0)) throw UsageError("the background margin must be positive", "segmentation options");
  if (iterations < 1) throw UsageError("GrabCut needs at least one iteration", "segmentation options");
  if (max_side < 64) throw UsageError("the GrabCut working size is too small", "segmentation options");
}

const std::array<std::array<int, 2>, 23>& hand_skeleton_edges() {
  static const std::array<std::array<int, 2>, 23> edges = {{
      {0, 1}, {1, 2}, {2, 3}, {3, 4},          // thumb
      {0, 5}, {5, 6}, {6, 7}, {7, 8},          // index
      {9, 10}, {10, 11}, {11, 12},             // middle
      {13, 14}, {14, 15}, {15, 16},            // ring
      {0, 17}, {17, 18}, {18, 19}, {19, 20},   // small
      {5, 9}, {9, 13}, {13, 17}, {0, 9}, {0, 13},  // palm
  }};
  return edges;
}

namespace {

void draw_skeleton(cv::Mat& label, const std::vector<cv::Point2f>& p, double width, int value) {
  const int thickness = std::max(1, static_cast<int>(std::lround(width)));
  for (const auto& e : hand_skeleton_edges()) {
    cv::line(label, p[e[0]], p[e[1]], cv::Scalar(value), thickness, cv::LINE_8);
  }
  const std::vector<cv::Point> palm = {p[0], p[1], p[5], p[9], p[13], p[17]};
  std::vector<cv::Point> hull;
  cv::convexHull(palm, hull);
  cv::fillConvexPoly(label, hull, cv::Scalar(value));
}

// Keeps the connected components that overlap `seed`, then fills their holes.
cv::Mat keep_seeded_components(const cv::Mat& mask, const cv::Mat& seed) {
  cv::Mat labels;
  const int count = cv::connectedComponents(mask, labels, 8, CV_32S);
  std::vector<char> keep(count, 0);
  for (int r = 0; r < mask.rows; ++r) {
    for (int c = 0; c < mask.cols; ++c) {
      if (seed.at<uchar>(r, c) != 0) keep[labels.at<int>(r, c)] = 1;
    }
  }
  keep[0] = 0;  // label 0 is the background
  cv::Mat out(mask.size(), CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < mask.rows; ++r) {
    for (int c = 0; c < mask.cols; ++c) {
      if (keep[labels.at<int>(r, c)]) out.at<uchar>(r, c) = 255;
    }
  }
  // Holes: background regions not connected to the border.
  cv::Mat flood = out.clone();
  cv::copyMakeBorder(flood, flood, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::floodFill(flood, cv::Point(0, 0), cv::Scalar(255));
  const cv::Mat holes = ~flood(cv::Rect(1, 1, out.cols, out.rows));
  return out | holes;
}

}  // namespace

cv::Mat segment_hand(const cv::Mat& rgb, const std::array<Eigen::Vector2d, 21>& landmarks,
                     const LandmarkGrabCutOptions& options) {
  options.check();
  if (rgb.empty() || rgb.type() != CV_8UC3) throw Error("segmentation needs an 8-bit RGB image", "segmentation");
  const double palm = (landmarks[9] - landmarks[0]).norm();
  if (!(palm > 2)) throw Error("the landmarks are degenerate (no palm)", "segmentation");

  // Work on the region around the hand, scaled down: GrabCut is slow on whole photos.
  double min_x = 1e30, min_y = 1e30, max_x = -1e30, max_y = -1e30;
  for (const auto& l : landmarks) {
    min_x = std::min(min_x, l.x());
    min_y = std::min(min_y, l.y());
    max_x = std::max(max_x, l.x());
    max_y = std::max(max_y, l.y());
  }
  const double pad = options.margin * palm * 1.5;
  const cv::Rect image_rect(0, 0, rgb.cols, rgb.rows);
  const cv::Rect roi =
      cv::Rect(cv::Point(static_cast<int>(std::floor(min_x - pad)), static_cast<int>(std::floor(min_y - pad))),
               cv::Point(static_cast<int>(std::ceil(max_x + pad)), static_cast<int>(std::ceil(max_y + pad)))) &
      image_rect;
  cv::Mat mask(rgb.size(), CV_8UC1, cv::Scalar(0));
  if (roi.width < 8 || roi.height < 8) return mask;
  const double scale = std::min(1.0, static_cast<double>(options.max_side) / std::max(roi.width, roi.height));
  cv::Mat work;
  cv::resize(rgb(roi), work, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::Mat bgr;
  cv::cvtColor(work, bgr, cv::COLOR_RGB2BGR);

  // Landmarks in the working image; OpenCV draws with pixel centres at integers.
  std::vector<cv::Point2f> p;
  for (const auto& l : landmarks) {
    p.emplace_back(static_cast<float>((l.x() - roi.x) * scale - 0.5),
                   static_cast<float>((l.y() - roi.y) * scale - 0.5));
  }
  const double palm_px = palm * scale;
  cv::Mat label(work.size(), CV_8UC1, cv::Scalar(cv::GC_BGD));
  draw_skeleton(label, p, 2 * options.margin * palm_px, cv::GC_PR_BGD);
  draw_skeleton(label, p, options.probable_width * palm_px, cv::GC_PR_FGD);
  cv::Mat sure(work.size(), CV_8UC1, cv::Scalar(0));
  draw_skeleton(sure, p, options.sure_width * palm_px, 255);
  label.setTo(cv::GC_FGD, sure);

  cv::Mat background_model, foreground_model;
  // GrabCut seeds its colour models' k-means from OpenCV's thread-local generator: reset it so a
  // view's mask does not depend on which thread segmented it or what ran there before.
  cv::theRNG() = cv::RNG(0x9e3779b97f4a7c15ULL);
  cv::grabCut(bgr, label, cv::Rect(), background_model, foreground_model, options.iterations,
              cv::GC_INIT_WITH_MASK);
  cv::Mat hand = (label == cv::GC_FGD) | (label == cv::GC_PR_FGD);
  hand = keep_seeded_components(hand, sure);

  cv::Mat full;
  cv::resize(hand, full, roi.size(), 0, 0, cv::INTER_LINEAR);
  cv::threshold(full, full, 127, 255, cv::THRESH_BINARY);
  full.copyTo(mask(roi));
  return mask;
}

}  // namespace hs
