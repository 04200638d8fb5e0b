#include "handsplatter/hands/palm_detector.h"

#include "handsplatter/core/error.h"
#include "handsplatter/hands/image_to_tensor.h"
#include "handsplatter/hands/model_io.h"

namespace hs::hands {

namespace {
constexpr std::size_t kPalmInputValues = std::size_t{kPalmInputSize} * kPalmInputSize * 3;
}  // namespace

PalmDetector::PalmDetector(const nn::Model& model, int threads)
    : model_name_(model.name()), interpreter_(model, threads), anchors_(palm_anchors()) {
  interpreter_.prepare();
  if (interpreter_.input_count() != 1 || interpreter_.output_count() != 2) {
    throw Error("not a palm detection model: expected 1 input and 2 outputs, found " +
                    std::to_string(interpreter_.input_count()) + " and " +
                    std::to_string(interpreter_.output_count()),
                model_name_);
  }
  expect_elements(interpreter_.input(0), kPalmInputValues, model_name_, "input image");
  // TensorsToDetectionsCalculator's default tensor order: boxes first, then scores.
  expect_elements(interpreter_.output(0), std::size_t{kPalmNumBoxes} * kPalmValuesPerBox,
                  model_name_, "palm boxes");
  expect_elements(interpreter_.output(1), kPalmNumBoxes, model_name_, "palm scores");
}

std::vector<PalmDetection> PalmDetector::detect(const cv::Mat& rgb, float min_score,
                                                cv::Mat* input) {
  RotatedRect roi = whole_image_roi(rgb.cols, rgb.rows);
  const std::array<float, 4> padding = pad_roi(kPalmInputSize, kPalmInputSize, roi);
  const std::span<float> tensor = interpreter_.input(0).data;
  crop_to_tensor(rgb, roi, kPalmInputSize, kPalmInputSize, BorderMode::kZero, tensor);
  if (input) *input = tensor_image(tensor, kPalmInputSize, kPalmInputSize);
  interpreter_.invoke();
  std::vector<PalmDetection> palms = weighted_non_max_suppression(
      decode_palm_tensors(interpreter_.output(0).data, interpreter_.output(1).data, anchors_,
                          min_score),
      kPalmSuppressionThreshold);
  for (PalmDetection& palm : palms) remove_letterbox(palm, padding);
  return palms;
}

}  // namespace hs::hands
