#include "handsplatter/pipeline/view_landmarks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "handsplatter/core/assets.h"
#include "handsplatter/core/parallel.h"

namespace hs {

std::string_view landmark_source_name(LandmarkSource source) {
  switch (source) {
    case LandmarkSource::kNone:
      return "none";
    case LandmarkSource::kDetected:
      return "detected";
    case LandmarkSource::kFromNeighbours:
      return "recovered-neighbours";
    case LandmarkSource::kFromProjection:
      return "recovered-projection";
  }
  return "none";
}

std::array<Eigen::Vector2d, 21> ViewLandmarks::pixels(int width, int height) const {
  std::array<Eigen::Vector2d, 21> out;
  for (int i = 0; i < 21; ++i) out[i] = hands::landmark_pixel(hand, i, width, height);
  return out;
}

ViewLandmarkFinder::ViewLandmarkFinder(const hands::HandLandmarkerOptions& options)
    : landmarker_(options),
      landmark_model_(nn::Model::load(asset_path(hands::landmark_model_file(options.complexity))),
                      options.threads > 0 ? options.threads : thread_count()) {}

ViewLandmarks ViewLandmarkFinder::detect(const cv::Mat& rgb) {
  ViewLandmarks result;
  const std::vector<hands::Hand> hands = landmarker_.detect(rgb);
  if (hands.empty()) return result;
  // One subject, one hand: the most confident one wins.
  const auto best = std::max_element(hands.begin(), hands.end(), [](const auto& a, const auto& b) {
    return a.presence < b.presence;
  });
  result.source = LandmarkSource::kDetected;
  result.hand = *best;
  return result;
}

ViewLandmarks ViewLandmarkFinder::run_on_rect(const cv::Mat& rgb, const hands::NormalizedRect& rect,
                                              LandmarkSource source, float min_presence) {
  ViewLandmarks result;
  auto hand = landmark_model_.run(rgb, rect, min_presence);
  if (!hand) return result;
  result.source = source;
  result.hand = std::move(*hand);
  return result;
}

int ViewLandmarkFinder::recover_from_neighbours(const std::vector<cv::Mat>& images,
                                                std::vector<ViewLandmarks>& views,
                                                const RecoveryOptions& options) {
  const int n = static_cast<int>(views.size());
  int recovered = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int i = 0; i < n; ++i) {
      if (views[i].found()) continue;
      ViewLandmarks best;
      for (int distance = 1; distance <= options.max_neighbour_distance && !best.found();
           ++distance) {
        for (int j : {i - distance, i + distance}) {
          if (j < 0 || j >= n || !views[j].found()) continue;
          const auto& neighbour = images[j];
          const auto rect = hands::rect_from_landmarks(views[j].pixels(neighbour.cols, neighbour.rows),
                                                neighbour.cols, neighbour.rows);
          ViewLandmarks candidate =
              run_on_rect(images[i], rect, LandmarkSource::kFromNeighbours, options.min_presence);
          if (candidate.found() &&
              (!best.found() || candidate.hand.presence > best.hand.presence)) {
            best = std::move(candidate);
          }
        }
      }
      if (best.found()) {
        views[i] = std::move(best);
        ++recovered;
        changed = true;
      }
    }
  }
  return recovered;
}

}  // namespace hs
