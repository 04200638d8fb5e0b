#include "handsplatter/hands/landmark_model.h"

#include "handsplatter/core/error.h"
#include "handsplatter/hands/image_to_tensor.h"
#include "handsplatter/hands/landmark_decode.h"
#include "handsplatter/hands/model_io.h"

namespace hs::hands {

namespace {
constexpr std::size_t kLandmarkInputValues = std::size_t{kLandmarkInputSize} * kLandmarkInputSize * 3;
constexpr std::size_t kLandmarkValues = 3 * kNumLandmarks;
// hand_landmark_cpu.pbtxt's SplitTensorVectorCalculator: outputs in the model's order.
constexpr int kScreenOutput = 0;
constexpr int kPresenceOutput = 1;
constexpr int kHandednessOutput = 2;
constexpr int kWorldOutput = 3;
}  // namespace

LandmarkModel::LandmarkModel(const nn::Model& model, int threads)
    : model_name_(model.name()), interpreter_(model, threads) {
  interpreter_.prepare();
  if (interpreter_.input_count() != 1 || interpreter_.output_count() != 4) {
    throw Error("not a hand landmark model: expected 1 input and 4 outputs, found " +
                    std::to_string(interpreter_.input_count()) + " and " +
                    std::to_string(interpreter_.output_count()),
                model_name_);
  }
  expect_elements(interpreter_.input(0), kLandmarkInputValues, model_name_, "input image");
  expect_elements(interpreter_.output(kScreenOutput), kLandmarkValues, model_name_,
                  "screen landmarks");
  expect_elements(interpreter_.output(kPresenceOutput), 1, model_name_, "hand presence");
  expect_elements(interpreter_.output(kHandednessOutput), 1, model_name_, "handedness");
  expect_elements(interpreter_.output(kWorldOutput), kLandmarkValues, model_name_,
                  "world landmarks");
}

std::optional<Hand> LandmarkModel::run(const cv::Mat& rgb, const NormalizedRect& rect,
                                       float min_presence, cv::Mat* input) {
  RotatedRect roi = roi_from_rect(rect, rgb.cols, rgb.rows);
  const std::array<float, 4> padding = pad_roi(kLandmarkInputSize, kLandmarkInputSize, roi);
  const std::span<float> tensor = interpreter_.input(0).data;
  crop_to_tensor(rgb, roi, kLandmarkInputSize, kLandmarkInputSize, BorderMode::kReplicate, tensor);
  if (input) *input = tensor_image(tensor, kLandmarkInputSize, kLandmarkInputSize);
  interpreter_.invoke();
  LandmarkTensors tensors;
  tensors.screen = interpreter_.output(kScreenOutput).data;
  tensors.presence = interpreter_.output(kPresenceOutput).data[0];
  tensors.handedness = interpreter_.output(kHandednessOutput).data[0];
  tensors.world = interpreter_.output(kWorldOutput).data;
  return decode_landmarks(tensors, rect, padding, min_presence);
}

}  // namespace hs::hands
