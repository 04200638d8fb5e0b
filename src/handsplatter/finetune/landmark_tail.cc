#include "handsplatter/finetune/landmark_tail.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/core/log.h"

namespace hs::finetune {

std::string_view tail_part_name(TailPart part) {
  switch (part) {
    case TailPart::kPoints: return "points";
    case TailPart::kHead: return "head";
    case TailPart::kTail: return "tail";
    case TailPart::kNet: return "net";
  }
  return "?";
}

std::optional<TailPart> tail_part_from_name(std::string_view name) {
  if (name == "points") return TailPart::kPoints;
  if (name == "head") return TailPart::kHead;
  if (name == "tail") return TailPart::kTail;
  if (name == "net") return TailPart::kNet;
  return std::nullopt;
}

void TuneOptions::check() const {
  if (epochs < 1) throw UsageError("--epochs must be at least 1", "--epochs");
  if (batch < 1) throw UsageError("--batch must be at least 1", "--batch");
  if (!(learning_rate > 0)) throw UsageError("--learning-rate must be positive", "--learning-rate");
  if (!(to_base >= 0)) throw UsageError("--to-base must not be negative", "--to-base");
  if (!(huber_px > 0)) throw UsageError("--huber-px must be positive", "--huber-px");
  if (!(hidden_weight >= 0 && hidden_weight <= 1)) throw UsageError("--hidden-weight must lie in [0, 1]", "--hidden-weight");
  if (!(z_weight >= 0) || !(distill_weight >= 0)) throw UsageError("distillation weights must not be negative", "--z-weight");
  if (from_scratch && part != TailPart::kNet) throw UsageError("--from-scratch trains the whole network: it needs --part net", "--from-scratch");
}

std::vector<LabelledCrop> read_labels(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "labels.jsonl";
  std::ifstream in(path);
  if (!in) throw Error("cannot read the crop labels", path.string());
  std::vector<LabelledCrop> crops;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = path.string() + " line " + std::to_string(number);
    if (line.empty()) continue;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    try {
      if (j.is_discarded() || !j.is_object()) throw Error("not a JSON object", where);
      LabelledCrop c;
      c.file = j.at("file").get<std::string>();
      c.capture = j.at("capture").get<std::string>();
      c.image = j.at("image").get<std::string>();
      const auto& roi = j.at("roi");
      if (!roi.is_array() || roi.size() != 5) throw Error("roi is not [cx, cy, w, h, rotation]", where);
      c.side = roi[2].get<double>();
      const auto& xy = j.at("xy");
      const auto& visible = j.at("visible");
      if (!xy.is_array() || xy.size() != 21 || !visible.is_array() || visible.size() != 21) {
        throw Error("xy and visible must hold 21 entries", where);
      }
      for (int l = 0; l < 21; ++l) {
        c.visible[l] = visible[l].get<bool>();
        if (xy[l].is_null()) continue;
        if (!xy[l].is_array() || xy[l].size() != 2) throw Error("point " + std::to_string(l) + " is not [x, y]", where);
        c.xy[2 * l] = xy[l][0].get<double>();
        c.xy[2 * l + 1] = xy[l][1].get<double>();
        if (!std::isfinite(c.xy[2 * l]) || !std::isfinite(c.xy[2 * l + 1])) {
          throw Error("point " + std::to_string(l) + " is not finite", where);
        }
        c.known[l] = true;
      }
      if (c.file.empty() || c.file.find("..") != std::string::npos || c.file.front() == '/') {
        throw Error("crop file '" + c.file + "' is not a path inside the folder", where);
      }
      crops.push_back(std::move(c));
    } catch (const nlohmann::json::exception& e) {
      throw Error(std::string("malformed crop label: ") + e.what(), where);
    }
  }
  if (crops.empty()) throw Error("no crops", path.string());
  return crops;
}

std::vector<float> crop_input(const cv::Mat& rgb) {
  std::vector<float> values;
  values.reserve(rgb.total() * 3);
  for (int y = 0; y < rgb.rows; ++y) {
    const std::uint8_t* row = rgb.ptr<std::uint8_t>(y);
    for (int i = 0; i < rgb.cols * 3; ++i) values.push_back(row[i] / 255.0f);
  }
  return values;
}

std::vector<float> read_crop_input(const std::filesystem::path& dir, const LabelledCrop& crop) {
  const std::filesystem::path path = dir / crop.file;
  const cv::Mat rgb = read_image_rgb(path);
  if (rgb.cols != 224 || rgb.rows != 224) throw Error("the crop is not 224 x 224", path.string());
  return crop_input(rgb);
}

namespace {

struct Graph {
  std::vector<nn::OpInfo> ops;
  std::vector<nn::TensorInfo> tensors;
  std::vector<int> producer;
  std::vector<std::vector<int>> consumers;
};

Graph graph_of(const nn::Model& model) {
  Graph g{model.ops(), model.tensors(), {}, {}};
  g.producer.assign(g.tensors.size(), -1);
  g.consumers.resize(g.tensors.size());
  for (std::size_t o = 0; o < g.ops.size(); ++o) {
    for (int t : g.ops[o].outputs) g.producer[static_cast<std::size_t>(t)] = static_cast<int>(o);
    for (int t : g.ops[o].inputs) {
      if (t >= 0) g.consumers[static_cast<std::size_t>(t)].push_back(static_cast<int>(o));
    }
  }
  return g;
}

// The constant behind a weight (a weight behind a DEQUANTIZE is that op's constant input), or
// -1 when it is no constant.
int constant_source(const Graph& g, int tensor) {
  const int p = g.producer[static_cast<std::size_t>(tensor)];
  const int source = p >= 0 && g.ops[static_cast<std::size_t>(p)].op == "DEQUANTIZE"
                         ? g.ops[static_cast<std::size_t>(p)].inputs[0] : tensor;
  return g.tensors[static_cast<std::size_t>(source)].constant ? source : -1;
}

}  // namespace

TailGraph find_tail(const nn::Model& model) {
  const Graph g = graph_of(model);
  auto fail = [&](const std::string& what) -> void {
    throw Error("not a tail this tool can train (conv, depthwise, mean, fully connected heads): " + what,
                model.name());
  };
  auto constant_of = [&](int tensor) {
    const int source = constant_source(g, tensor);
    if (source < 0) fail("weight '" + g.tensors[static_cast<std::size_t>(tensor)].name + "' is not constant");
    return source;
  };
  auto producer_op = [&](int tensor, const std::string& op) -> const nn::OpInfo& {
    const int p = g.producer[static_cast<std::size_t>(tensor)];
    if (p < 0 || g.ops[static_cast<std::size_t>(p)].op != op) fail("'" + g.tensors[static_cast<std::size_t>(tensor)].name + "' is not made by " + op);
    return g.ops[static_cast<std::size_t>(p)];
  };
  auto relu6_same_stride1 = [&](const nn::OpInfo& op) {
    if (op.options.find("act=RELU6") == std::string::npos || op.options.find("padding=SAME") == std::string::npos ||
        op.options.find("stride=1x1") == std::string::npos) {
      fail(op.op + " with " + op.options);
    }
  };

  TailGraph t;
  int mean_op = -1;
  for (std::size_t o = 0; o < g.ops.size(); ++o) {
    if (g.ops[o].op == "MEAN") mean_op = static_cast<int>(o);
  }
  if (mean_op < 0) fail("no MEAN");
  const nn::OpInfo& mean = g.ops[static_cast<std::size_t>(mean_op)];
  t.pooled = mean.outputs[0];
  const nn::OpInfo& depthwise = producer_op(mean.inputs[0], "DEPTHWISE_CONV_2D");
  relu6_same_stride1(depthwise);
  const nn::OpInfo& expand = producer_op(depthwise.inputs[0], "CONV_2D");
  relu6_same_stride1(expand);
  t.cut = expand.inputs[0];

  const std::vector<int> outputs = model.outputs();
  if (outputs.size() != 4) fail("not four outputs");
  for (int fc : g.consumers[static_cast<std::size_t>(t.pooled)]) {
    const nn::OpInfo& op = g.ops[static_cast<std::size_t>(fc)];
    if (op.op != "FULLY_CONNECTED" || op.options.find("act=NONE") == std::string::npos) fail(op.op + " after the mean");
    int out = op.outputs[0];
    if (std::find(outputs.begin(), outputs.end(), out) == outputs.end()) {
      const auto& next = g.consumers[static_cast<std::size_t>(out)];
      if (next.size() != 1 || g.ops[static_cast<std::size_t>(next[0])].op != "LOGISTIC") fail("a head that is not linear or logistic");
      out = g.ops[static_cast<std::size_t>(next[0])].outputs[0];
    }
    const auto k = static_cast<std::size_t>(std::find(outputs.begin(), outputs.end(), out) - outputs.begin());
    if (k >= 4) fail("a head that ends in no output");
    t.head_out[k] = op.outputs[0];
    t.head_w[k] = constant_of(op.inputs[1]);
    t.head_b[k] = constant_of(op.inputs[2]);
  }
  for (int k = 0; k < 4; ++k) {
    if (t.head_w[static_cast<std::size_t>(k)] < 0) fail("output " + std::to_string(k) + " has no head");
  }
  return t;
}

std::vector<NetLayer> net_layers(const nn::Model& model, const TailGraph& graph, int from) {
  const Graph g = graph_of(model);
  auto fail = [&](std::size_t o, const std::string& what) -> void {
    throw Error("op " + std::to_string(o) + " (" + g.ops[o].op + " " + g.ops[o].options + "): " + what +
                    "; the whole network can be trained only as convolutions, additions and a mean",
                model.name());
  };
  const auto& readers = g.consumers.at(static_cast<std::size_t>(from));
  if (readers.empty()) throw Error("no op reads '" + g.tensors[static_cast<std::size_t>(from)].name + "'", model.name());
  std::vector<NetLayer> layers;
  std::set<int> known = {from};
  for (auto o = static_cast<std::size_t>(*std::min_element(readers.begin(), readers.end())); o < g.ops.size(); ++o) {
    const nn::OpInfo& op = g.ops[o];
    if (op.op == "DEQUANTIZE") continue;
    NetLayer layer;
    layer.op = op.op;
    layer.output = op.outputs.at(0);
    const bool option_act_none = op.options.find("act=NONE") != std::string::npos;
    layer.relu6 = op.options.find("act=RELU6") != std::string::npos;
    if (op.op == "CONV_2D" || op.op == "DEPTHWISE_CONV_2D") {
      if (op.options.find("padding=SAME") == std::string::npos || op.options.find("dilation=1x1") == std::string::npos ||
          (op.op == "DEPTHWISE_CONV_2D" && op.options.find("multiplier=1") == std::string::npos) ||
          (!layer.relu6 && !option_act_none)) {
        fail(o, "options it cannot rebuild");
      }
      if (op.options.find("stride=2x2") != std::string::npos) {
        layer.stride = 2;
      } else if (op.options.find("stride=1x1") == std::string::npos) {
        fail(o, "a stride other than 1 or 2");
      }
      layer.inputs = {op.inputs.at(0)};
      layer.weights = constant_source(g, op.inputs.at(1));
      layer.bias = op.inputs.size() > 2 && op.inputs[2] >= 0 ? constant_source(g, op.inputs[2]) : -1;
      if (layer.weights < 0 || layer.bias < 0) fail(o, "weights or bias not constant");
    } else if (op.op == "ADD") {
      if (!option_act_none) fail(o, "an activation");
      layer.inputs = {op.inputs.at(0), op.inputs.at(1)};
    } else if (op.op == "MEAN") {
      if (layer.output != graph.pooled) fail(o, "a mean that is not the pooling before the heads");
      layer.inputs = {op.inputs.at(0)};
    } else {
      fail(o, "an op");
    }
    for (int t : layer.inputs) {
      if (!known.count(t)) fail(o, "an input no earlier layer made");
    }
    known.insert(layer.output);
    layers.push_back(layer);
    if (layer.output == graph.pooled) break;
  }
  if (layers.empty() || layers.back().output != graph.pooled) {
    throw Error("the network does not reach the pooling before the heads", model.name());
  }
  std::set<int> read_later;
  for (auto it = layers.rbegin(); it != layers.rend(); ++it) {
    for (int t : it->inputs) {
      if (read_later.insert(t).second) it->freed.push_back(t);
    }
  }
  return layers;
}

namespace {

torch::Tensor tensor_of(const nn::Model& model, int tensor) {
  std::vector<float> values = model.constant(tensor);
  const std::vector<nn::TensorInfo> tensors = model.tensors();
  std::vector<std::int64_t> shape;
  for (int d : tensors[static_cast<std::size_t>(tensor)].shape) shape.push_back(d);
  return torch::from_blob(values.data(), {static_cast<std::int64_t>(values.size())}, torch::kFloat32)
      .clone()
      .reshape(shape);
}

std::vector<float> values_of(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().contiguous().to(torch::kFloat32);
  return {c.data_ptr<float>(), c.data_ptr<float>() + c.numel()};
}

// A convolution's weights between the .tflite's layouts (OHWI; a depthwise 1HWC) and torch's
// (OIHW; a depthwise [C, 1, H, W]), one pair so that reading and writing back cannot disagree.
std::vector<std::int64_t> to_torch_order(bool depthwise) {
  return depthwise ? std::vector<std::int64_t>{3, 0, 1, 2} : std::vector<std::int64_t>{0, 3, 1, 2};
}
std::vector<std::int64_t> to_tflite_order(bool depthwise) {
  return depthwise ? std::vector<std::int64_t>{1, 2, 3, 0} : std::vector<std::int64_t>{0, 2, 3, 1};
}

}  // namespace

Features extract_features(const nn::Model& model, const std::filesystem::path& dir,
                          const std::vector<LabelledCrop>& crops, const TuneOptions& options, int threads) {
  const TailPart part = options.part;
  const TailGraph tail = find_tail(model);
  const std::vector<nn::TensorInfo> tensors = model.tensors();
  const int keep = part == TailPart::kTail ? tail.cut : tail.pooled;
  const std::string keep_name = part == TailPart::kNet ? std::string() : tensors[static_cast<std::size_t>(keep)].name;
  std::array<std::string, 4> head_names;
  for (std::size_t k = 0; k < 4; ++k) head_names[k] = tensors[static_cast<std::size_t>(tail.head_out[k])].name;

  const auto n = static_cast<std::int64_t>(crops.size());
  Features f;
  f.x = part == TailPart::kNet    ? torch::zeros({n, 3, 224, 224})
        : part == TailPart::kTail ? torch::zeros({n, 192, 7, 7})
                                  : torch::zeros({n, 1152});
  f.landmarks = torch::zeros({n, 63});
  f.presence = torch::zeros({n});
  f.handedness = torch::zeros({n});
  f.world = torch::zeros({n, 63});
  f.target = torch::zeros({n, 21, 2});
  f.weight = torch::zeros({n, 21});

  nn::Interpreter interpreter(model, threads);
  interpreter.prepare();
  std::int64_t row = 0;
  interpreter.set_observer([&](int, const nn::OpInfo&, nn::ConstTensorView out) {
    auto copy_to = [&](torch::Tensor dst) {
      torch::Tensor src = torch::from_blob(const_cast<float*>(out.data.data()), {static_cast<std::int64_t>(out.data.size())}, torch::kFloat32);
      dst.copy_(src.reshape(dst.sizes()));
    };
    if (!keep_name.empty() && out.name == keep_name) {
      if (part == TailPart::kTail) {
        torch::Tensor src = torch::from_blob(const_cast<float*>(out.data.data()), {7, 7, 192}, torch::kFloat32);
        f.x[row].copy_(src.permute({2, 0, 1}));
      } else {
        copy_to(f.x[row]);
      }
    }
    if (out.name == head_names[0]) copy_to(f.landmarks[row]);
    if (out.name == head_names[1]) f.presence[row] = out.data[0];
    if (out.name == head_names[2]) f.handedness[row] = out.data[0];
    if (out.name == head_names[3]) copy_to(f.world[row]);
  });
  for (const LabelledCrop& crop : crops) {
    const std::vector<float> input = read_crop_input(dir, crop);
    std::copy(input.begin(), input.end(), interpreter.input(0).data.begin());
    if (part == TailPart::kNet) {
      f.x[row].copy_(torch::from_blob(const_cast<float*>(input.data()), {224, 224, 3}, torch::kFloat32).permute({2, 0, 1}));
    }
    interpreter.invoke();
    for (int l = 0; l < 21; ++l) {
      if (options.base_tips && l % 4 == 0 && l > 0) {
        f.target[row][l][0] = f.landmarks[row][3 * l];
        f.target[row][l][1] = f.landmarks[row][3 * l + 1];
        f.weight[row][l] = 1.0;
        continue;
      }
      if (!crop.known[static_cast<std::size_t>(l)]) continue;
      f.target[row][l][0] = crop.xy[static_cast<std::size_t>(2 * l)];
      f.target[row][l][1] = crop.xy[static_cast<std::size_t>(2 * l + 1)];
      f.weight[row][l] = crop.visible[static_cast<std::size_t>(l)] ? 1.0 : options.hidden_weight;
    }
    ++row;
  }
  return f;
}

LandmarkTailImpl::LandmarkTailImpl(const nn::Model& model, const TailGraph& graph, TailPart part)
    : part_(part), graph_(graph) {
  auto add = [&](const std::string& name, torch::Tensor value, bool trained) {
    torch::Tensor p = register_parameter(name, value, trained);
    if (trained) base_.emplace_back(p, value.detach().clone());
    return p;
  };
  const bool tail = part == TailPart::kTail || part == TailPart::kNet;
  if (tail) {
    layers_ = net_layers(model, graph, part == TailPart::kNet ? model.inputs().at(0) : graph.cut);
    for (const NetLayer& layer : layers_) {
      if (layer.weights < 0) continue;
      const torch::Tensor w = tensor_of(model, layer.weights);
      layer_w_[layer.weights] = add("w" + std::to_string(layer.weights),
                                    w.permute(to_torch_order(layer.op == "DEPTHWISE_CONV_2D")).contiguous(), true);
      layer_w_[layer.bias] = add("b" + std::to_string(layer.bias), tensor_of(model, layer.bias), true);
    }
  }
  const char* names[] = {"landmarks", "presence", "handedness", "world"};
  for (std::size_t k = 0; k < 4; ++k) {
    const bool trained = tail || (k == 0 && part == TailPart::kHead);
    head_w_[k] = add(std::string(names[k]) + "_w", tensor_of(model, graph.head_w[k]), trained);
    head_b_[k] = add(std::string(names[k]) + "_b", tensor_of(model, graph.head_b[k]), trained);
  }
  if (part == TailPart::kPoints) {
    const std::int64_t n = head_w_[0].size(0);
    points_a_ = add("points_a", torch::eye(n), true);
    points_c_ = add("points_c", torch::zeros({n}), true);
  }
}

torch::Tensor LandmarkTailImpl::pooled_by_layers(const torch::Tensor& x) const {
  std::map<int, torch::Tensor> value = {{layers_.front().inputs.front(), x}};
  for (const NetLayer& layer : layers_) {
    const torch::Tensor& in = value.at(layer.inputs[0]);
    torch::Tensor out;
    if (layer.op == "ADD") {
      out = in + value.at(layer.inputs[1]);
    } else if (layer.op == "MEAN") {
      out = in.mean({2, 3});
    } else {
      // SAME as TensorFlow pads it: the odd pixel after, not before.
      const torch::Tensor& w = layer_w_.at(layer.weights);
      std::vector<std::int64_t> pad;
      for (int axis : {3, 2}) {
        const std::int64_t size = in.size(axis), k = w.size(axis), s = layer.stride;
        const std::int64_t total = std::max<std::int64_t>((size + s - 1) / s * s - s + k - size, 0);
        pad.insert(pad.end(), {total / 2, total - total / 2});
      }
      const std::int64_t groups = layer.op == "DEPTHWISE_CONV_2D" ? in.size(1) : 1;
      out = torch::nn::functional::conv2d(
          torch::constant_pad_nd(in, pad), w,
          torch::nn::functional::Conv2dFuncOptions().bias(layer_w_.at(layer.bias)).stride(layer.stride).groups(groups));
    }
    if (layer.relu6) out = torch::clamp(out, 0, 6);
    for (int t : layer.freed) value.erase(t);
    value[layer.output] = out;
  }
  return value.at(graph_.pooled);
}

LandmarkTailImpl::Out LandmarkTailImpl::forward(const torch::Tensor& x) {
  const torch::Tensor pooled = layers_.empty() ? x : pooled_by_layers(x);
  Out out;
  out.landmarks = torch::nn::functional::linear(pooled, head_w_[0], head_b_[0]);
  if (part_ == TailPart::kPoints) out.landmarks = torch::nn::functional::linear(out.landmarks, points_a_, points_c_);
  out.presence = torch::nn::functional::linear(pooled, head_w_[1], head_b_[1]).squeeze(1);
  out.handedness = torch::nn::functional::linear(pooled, head_w_[2], head_b_[2]).squeeze(1);
  out.world = torch::nn::functional::linear(pooled, head_w_[3], head_b_[3]);
  return out;
}

std::map<int, std::vector<float>> LandmarkTailImpl::constants() const {
  std::map<int, std::vector<float>> c;
  for (const NetLayer& layer : layers_) {
    if (layer.weights < 0) continue;
    c[layer.weights] = values_of(layer_w_.at(layer.weights).permute(to_tflite_order(layer.op == "DEPTHWISE_CONV_2D")));
    c[layer.bias] = values_of(layer_w_.at(layer.bias));
  }
  if (part_ == TailPart::kPoints) {
    torch::NoGradGuard no_grad;
    c[graph_.head_w[0]] = values_of(points_a_.matmul(head_w_[0]));
    c[graph_.head_b[0]] = values_of(points_a_.matmul(head_b_[0]) + points_c_);
    return c;
  }
  for (std::size_t k = 0; k < 4; ++k) {
    if (part_ == TailPart::kHead && k != 0) continue;
    c[graph_.head_w[k]] = values_of(head_w_[k]);
    c[graph_.head_b[k]] = values_of(head_b_[k]);
  }
  return c;
}

torch::Tensor LandmarkTailImpl::distance_to_base() const {
  torch::Tensor d = torch::zeros({});
  for (const auto& [p, base] : base_) d = d + (p - base).pow(2).mean();
  return d;
}

void LandmarkTailImpl::start_from_scratch() {
  if (part_ != TailPart::kNet) throw UsageError("only the whole network can start from scratch", "--from-scratch");
  torch::NoGradGuard no_grad;
  // The additions' later-made input is a block's branch: zero there, each block starts as the
  // identity, so the activations do not grow with depth (there is no normalisation to hold them).
  std::set<int> branch_out;
  std::map<int, std::size_t> made_by;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const NetLayer& layer = layers_[i];
    if (layer.op == "ADD") {
      const int a = layer.inputs[0], b = layer.inputs[1];
      branch_out.insert(made_by.count(a) > 0 && made_by.count(b) > 0 && made_by[a] < made_by[b] ? b : a);
    }
    made_by[layer.output] = i;
  }
  for (const NetLayer& layer : layers_) {
    if (layer.weights < 0) continue;
    torch::Tensor& w = layer_w_.at(layer.weights);
    const double fan_in = static_cast<double>(w.size(1) * w.size(2) * w.size(3));   // OIHW; depthwise [C, 1, H, W]
    const double gain = branch_out.count(layer.output) > 0 ? 0.0 : layer.relu6 ? 2.0 : 1.0;
    w.normal_(0, std::sqrt(gain / fan_in));
    layer_w_.at(layer.bias).zero_();
  }
  for (std::size_t k = 0; k < 4; ++k) {
    head_w_[k].normal_(0, std::sqrt(1.0 / static_cast<double>(head_w_[k].size(1))));
    head_b_[k].zero_();
  }
  // The points in crop pixels: x and y start at the crop's centre (224 / 2), z at 0.
  head_b_[0].view({21, 3}).slice(1, 0, 2).fill_(112.0);
  for (auto& [p, base] : base_) base.zero_();
}

torch::Tensor tune_loss(LandmarkTail& tail, const Features& data, const torch::Tensor& rows,
                        const TuneOptions& options) {
  const auto out = tail->forward(data.x.index_select(0, rows));
  const torch::Tensor points = out.landmarks.reshape({-1, 21, 3});
  const torch::Tensor target = data.target.index_select(0, rows);
  const torch::Tensor weight = data.weight.index_select(0, rows);
  // Huber on the point's distance (pixels), weighted per point.
  const torch::Tensor distance = (points.slice(2, 0, 2) - target).pow(2).sum(2).add(1e-6).sqrt();
  const double d = options.huber_px;
  const torch::Tensor huber = torch::where(distance < d, 0.5 * distance.pow(2) / d, distance - 0.5 * d);
  torch::Tensor loss = (huber * weight).sum() / weight.sum().clamp_min(1);
  const torch::Tensor base = data.landmarks.index_select(0, rows).reshape({-1, 21, 3});
  loss = loss + options.z_weight * (points.select(2, 2) - base.select(2, 2)).pow(2).mean() / d;
  if (options.part == TailPart::kTail || options.part == TailPart::kNet) {
    loss = loss + options.distill_weight *
                      ((out.presence - data.presence.index_select(0, rows)).pow(2).mean() +
                       (out.handedness - data.handedness.index_select(0, rows)).pow(2).mean() +
                       // world points in metres: compared in centimetres
                       1e4 * (out.world - data.world.index_select(0, rows)).pow(2).mean());
  }
  return loss;
}

std::vector<EpochLoss> tune(LandmarkTail& tail, const Features& train, const Features& validate,
                            const TuneOptions& options) {
  options.check();
  torch::manual_seed(options.seed);
  if (options.from_scratch) tail->start_from_scratch();
  std::vector<torch::Tensor> trained;
  for (const auto& p : tail->parameters()) {
    if (p.requires_grad()) trained.push_back(p);
  }
  torch::optim::Adam adam(trained, torch::optim::AdamOptions(options.learning_rate));
  const std::int64_t n = train.x.size(0);
  auto mean_loss = [&](const Features& data) {
    torch::NoGradGuard no_grad;
    const std::int64_t m = data.x.size(0);
    double sum = 0;
    const std::int64_t chunk = options.part == TailPart::kNet ? 32 : 256;   // whole crops: their activations
    for (std::int64_t start = 0; start < m; start += chunk) {
      const std::int64_t end = std::min(m, start + chunk);
      sum += tune_loss(tail, data, torch::arange(start, end), options).item<double>() * static_cast<double>(end - start);
    }
    return sum / static_cast<double>(m);
  };
  std::vector<EpochLoss> history;
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    const torch::Tensor order = torch::randperm(n, torch::kLong);
    for (std::int64_t start = 0; start < n; start += options.batch) {
      const torch::Tensor rows = order.slice(0, start, std::min(n, start + options.batch));
      adam.zero_grad();
      const torch::Tensor loss = tune_loss(tail, train, rows, options) + options.to_base * tail->distance_to_base();
      loss.backward();
      adam.step();
    }
    EpochLoss e{epoch, mean_loss(train), validate.x.defined() && validate.x.size(0) > 0 ? mean_loss(validate) : NAN};
    log_info("epoch " + std::to_string(epoch) + ": train " + std::to_string(e.train) + ", validate " +
             std::to_string(e.validate));
    history.push_back(e);
  }
  return history;
}

}  // namespace hs::finetune
