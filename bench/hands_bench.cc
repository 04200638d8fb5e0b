// MediaPipe Hands on a whole photo (palm detection + landmark model per hand, pre- and
// post-processing included): the per-view cost of the landmark stage of the pipeline.
#include <benchmark/benchmark.h>

#include <string>

#include "handsplatter/core/image.h"
#include "handsplatter/hands/hand_landmarker.h"
#include "handsplatter/hands/image_to_tensor.h"

namespace {

const std::string kImages = std::string(HS_TEST_DATA_DIR) + "/mediapipe/";

// Args: complexity (0 lite, 1 full), threads.
void BM_HandLandmarkerPhoto(benchmark::State& state) {
  hs::hands::HandLandmarkerOptions options;
  options.complexity = static_cast<hs::hands::ModelComplexity>(state.range(0));
  options.threads = static_cast<int>(state.range(1));
  hs::hands::HandLandmarker landmarker(options);
  const cv::Mat image = hs::read_image_rgb(kImages + "thumbs_up_1920x1280.png");
  std::size_t hands = 0;
  for (auto _ : state) {
    hands = landmarker.detect(image).size();
    benchmark::DoNotOptimize(hands);
  }
  state.counters["hands"] = static_cast<double>(hands);
}
BENCHMARK(BM_HandLandmarkerPhoto)
    ->ArgNames({"full", "threads"})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()  // the model's worker threads too: on a shared machine the CPU
    ->UseRealTime();           // time is the steadier figure

// The rotated 224 x 224 crop alone (the landmark model's pre-processing).
void BM_CropToTensor224(benchmark::State& state) {
  const cv::Mat image = hs::read_image_rgb(kImages + "thumbs_up_1920x1280.png");
  const hs::hands::RotatedRect roi{780.f, 750.f, 876.f, 876.f, -1.3f};
  std::vector<float> tensor(224 * 224 * 3);
  for (auto _ : state) {
    hs::hands::crop_to_tensor(image, roi, 224, 224, hs::hands::BorderMode::kReplicate, tensor);
    benchmark::DoNotOptimize(tensor.data());
  }
}
BENCHMARK(BM_CropToTensor224)->Unit(benchmark::kMicrosecond);

}  // namespace
