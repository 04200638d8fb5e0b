// `handsplatter model-dump MODEL.tflite [--image IMAGE]`: the model's operators as the nn
// interpreter reads them, one line each (index, name, version, options, input and output
// tensors with shapes). With --image, the image is resized to the model's input (bilinear,
// RGB in [0, 1], as MediaPipe's hand models take it), run, and each executed op's output is
// printed with its minimum, maximum and mean: a layer-by-layer dump for comparing runtimes.
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <string>

#include "commands.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/nn/interpreter.h"
#include "flags.h"

namespace hs::cli {

namespace {

struct ModelDumpArgs {
  std::string model;
  std::string image;
};

std::string shape_text(std::span<const int> shape) {
  std::string text = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) text += (i ? "," : "") + std::to_string(shape[i]);
  return text + "]";
}

std::string tensor_text(const std::vector<nn::TensorInfo>& tensors, int index) {
  if (index < 0) return "-";
  const nn::TensorInfo& t = tensors[index];
  return t.name + shape_text(t.shape) + (t.type == "FLOAT32" ? "" : ":" + t.type) + (t.constant ? "(const)" : "");
}

void fill_from_image(const std::string& path, nn::TensorView input, const std::string& model) {
  if (input.shape.size() != 4 || input.shape[0] != 1 || input.shape[3] != 3) {
    throw Error("--image needs a [1, H, W, 3] input, the model's is " + shape_text(input.shape), model);
  }
  const cv::Mat rgb = read_image_rgb(path);
  cv::Mat resized;
  cv::resize(rgb, resized, cv::Size(input.shape[2], input.shape[1]), 0, 0, cv::INTER_LINEAR);
  for (int y = 0; y < resized.rows; ++y) {
    for (int x = 0; x < resized.cols; ++x) {
      const cv::Vec3b& p = resized.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) input.data[(static_cast<std::size_t>(y) * resized.cols + x) * 3 + c] = p[c] / 255.0f;
    }
  }
}

void run_model_dump(const ModelDumpArgs& args) {
  const nn::Model model = nn::Model::load(args.model);
  const std::vector<nn::TensorInfo> tensors = model.tensors();
  const std::vector<nn::OpInfo> ops = model.ops();
  for (std::size_t k = 0; k < ops.size(); ++k) {
    const nn::OpInfo& op = ops[k];
    std::string line = "op " + std::to_string(k) + " " + op.op + " v" + std::to_string(op.version);
    if (!op.options.empty()) line += " " + op.options;
    line += " | in:";
    for (const int t : op.inputs) line += " " + tensor_text(tensors, t);
    line += " | out:";
    for (const int t : op.outputs) line += " " + tensor_text(tensors, t);
    std::printf("%s\n", line.c_str());
  }
  for (const int t : model.inputs()) std::printf("input %s\n", tensor_text(tensors, t).c_str());
  for (const int t : model.outputs()) std::printf("output %s\n", tensor_text(tensors, t).c_str());
  if (args.image.empty()) return;

  nn::Interpreter interpreter(model, 1);
  interpreter.prepare();
  fill_from_image(args.image, interpreter.input(0), args.model);
  interpreter.set_observer([](int index, const nn::OpInfo& op, nn::ConstTensorView out) {
    double lo = out.data[0], hi = out.data[0], sum = 0;
    for (const float v : out.data) {
      lo = std::min<double>(lo, v);
      hi = std::max<double>(hi, v);
      sum += v;
    }
    std::printf("value %d %s %s%s min %.6g max %.6g mean %.6g\n", index, op.op.c_str(), std::string(out.name).c_str(),
                shape_text(out.shape).c_str(), lo, hi, sum / static_cast<double>(out.data.size()));
  });
  interpreter.invoke();
}

}  // namespace

void register_model_dump(CLI::App& app) {
  auto args = std::make_shared<ModelDumpArgs>();
  CLI::App* cmd = app.add_subcommand("model-dump", "List a .tflite model's operators; with --image, every layer's output range");
  add_bound(*cmd, "model", args->model, "the .tflite file")->required();
  add_bound(*cmd, "--image", args->image, "run the model on this image, resized to its input, and print each layer");
  cmd->callback([args] { run_model_dump(*args); });
}

}  // namespace hs::cli
