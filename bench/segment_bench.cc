// Hand masks by landmark-seeded GrabCut (the masks stage of `measure`): time per view and
// agreement with the true masks, over the GrabCut working size and iteration count. The views
// are a small synthetic capture rendered once at the demo's photo size; the landmarks are the
// MediaPipe port's, as in the pipeline.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "handsplatter/core/image.h"
#include "handsplatter/hands/hand_landmarker.h"
#include "handsplatter/segment/landmark_grabcut.h"
#include "handsplatter/synth/capture.h"

namespace {

struct View {
  cv::Mat rgb, truth;
  std::array<Eigen::Vector2d, 21> landmarks;
};

const std::vector<View>& views() {
  static const std::vector<View> loaded = [] {
    const auto dir = std::filesystem::temp_directory_path() / "hs_segment_bench_capture";
    if (!std::filesystem::exists(dir / "truth" / "capture.json")) {
      std::filesystem::remove_all(dir);
      hs::CaptureOptions capture;
      capture.width = 960, capture.height = 720;
      capture.views = 8;  // every 8th of the demo's arc, edge-on views included
      capture.samples_per_axis = 2;
      hs::write_capture(capture, dir);
    }
    hs::hands::HandLandmarker landmarker({});
    std::vector<View> out;
    for (const auto& entry : std::filesystem::directory_iterator(dir / "images")) {
      View v;
      v.rgb = hs::read_image_rgb(entry.path());
      const auto hands = landmarker.detect(v.rgb);
      if (hands.empty()) continue;
      for (int l = 0; l < 21; ++l) v.landmarks[l] = hs::hands::landmark_pixel(hands[0], l, v.rgb.cols, v.rgb.rows);
      v.truth = hs::read_mask(dir / "truth" / "masks" / entry.path().filename());
      out.push_back(std::move(v));
    }
    return out;
  }();
  return loaded;
}

// Scored inside the landmarks' box widened by a third of the palm length: the true masks
// include the forearm, which the landmark prompt leaves out by design.
struct Score {
  double iou = 0, precision = 0, recall = 0;
};
Score score(const View& v, const cv::Mat& mask) {
  double min_x = 1e30, min_y = 1e30, max_x = -1e30, max_y = -1e30;
  for (const auto& l : v.landmarks) {
    min_x = std::min(min_x, l.x()), max_x = std::max(max_x, l.x());
    min_y = std::min(min_y, l.y()), max_y = std::max(max_y, l.y());
  }
  const double pad = (v.landmarks[9] - v.landmarks[0]).norm() / 3;
  const cv::Rect box = cv::Rect(cv::Point(int(min_x - pad), int(min_y - pad)), cv::Point(int(max_x + pad), int(max_y + pad))) &
                       cv::Rect(0, 0, mask.cols, mask.rows);
  const cv::Mat a = mask(box) > 0, b = v.truth(box) > 0;
  const double both = cv::countNonZero(a & b), either = cv::countNonZero(a | b);
  return {either > 0 ? both / either : 1.0, both / std::max(1, cv::countNonZero(a)),
          both / std::max(1, cv::countNonZero(b))};
}

// Args: GrabCut working size (long side, px), iterations, probable band and background margin
// (hundredths of the palm length).
void BM_LandmarkGrabCut(benchmark::State& state) {
  hs::LandmarkGrabCutOptions options;
  options.max_side = static_cast<int>(state.range(0));
  options.iterations = static_cast<int>(state.range(1));
  options.probable_width = state.range(2) / 100.0;
  options.margin = state.range(3) / 100.0;
  const auto& vs = views();
  Score sum;
  std::size_t runs = 0;
  for (auto _ : state) {
    for (const View& v : vs) {
      const Score s = score(v, hs::segment_hand(v.rgb, v.landmarks, options));
      sum.iou += s.iou, sum.precision += s.precision, sum.recall += s.recall;
      ++runs;
    }
  }
  state.counters["views"] = static_cast<double>(vs.size());
  state.counters["IoU"] = sum.iou / std::max<std::size_t>(runs, 1);
  state.counters["precision"] = sum.precision / std::max<std::size_t>(runs, 1);
  state.counters["recall"] = sum.recall / std::max<std::size_t>(runs, 1);
  state.counters["s_per_view"] = benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LandmarkGrabCut)
    ->ArgNames({"side", "iterations", "band", "margin"})
    ->Args({640, 5, 55, 60})  // the first defaults
    ->Args({320, 3, 55, 60})
    ->Args({320, 3, 30, 35})
    ->Args({320, 3, 25, 35})  // the defaults
    ->Args({320, 3, 25, 30})
    ->Args({320, 3, 20, 30})
    ->Args({480, 3, 25, 30})
    ->Args({320, 5, 25, 30})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
