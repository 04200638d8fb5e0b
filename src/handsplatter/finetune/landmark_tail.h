// Fine-tuning the tail of MediaPipe's hand landmark network with libtorch (issue 34): the
// network up to a cut is run by our own interpreter (nn/) and stays frozen; the part after it
// is rebuilt in torch from the .tflite's own weights, trained to put the 21 points at the joint
// centres, and written back into the same graph (nn::Model::with_constants), so `handsplatter`
// runs the result with no new runtime and at the same speed. `net` has no cut: torch runs and
// trains all of it from the crop's pixels.
//
// Three parts can be trained (TailPart):
//   points a correction of MediaPipe's 21 points from those points alone (an affine map of the
//         63 outputs, from the identity), the image seen only through them: the ablation that
//         tells what the image adds. It folds into the landmark head (A W, A b + c), so the
//         result is the same graph;
//   head  the landmark head alone (fully connected, 1152 pooled features -> 63): the features
//         MediaPipe learned on real photos stay exactly as they are;
//   tail  the last block too (1 x 1 expansion 192 -> 1152, ReLU6, 3 x 3 depthwise, ReLU6, mean)
//         and every head; the other heads (presence, handedness, world points) are distilled
//         towards the base model's own outputs so that they keep meaning what they meant;
//   net   the whole network from the crop's pixels, every layer rebuilt in torch from the
//         graph's own ops (the convolutions, depthwise convolutions, additions, the mean and the
//         heads: anything else is an error naming the op), the other heads distilled as for tail.
// All are pulled towards the base weights (points: towards the identity) (an L2 penalty on the difference, "L2-SP"), for the
// same reason. The points' z (depth) is distilled towards the base model's, as no truth here
// is in MediaPipe's depth units.
//
// Threading: torch's intra-op threads (torch::set_num_threads) and the interpreter's `threads`.
// Deterministic for a seed and a thread count.
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "handsplatter/core/describe.h"
#include "handsplatter/nn/interpreter.h"

namespace hs::finetune {

enum class TailPart { kPoints, kHead, kTail, kNet };
std::string_view tail_part_name(TailPart part);  // "points", "head", "tail", "net"
std::optional<TailPart> tail_part_from_name(std::string_view name);
HS_DESCRIBE_ENUM(TailPart, tail_part_name, tail_part_from_name)

// One crop of labels.jsonl (train/landmark_crops.h writes them).
struct LabelledCrop {
  std::string file, capture, image;
  double side = 0;                     // the crop's side in image pixels (its roi)
  std::array<double, 42> xy{};         // true joint centres, crop pixels, x0 y0 x1 y1 ...
  std::array<bool, 21> known{};        // projected at all
  std::array<bool, 21> visible{};
};

// DIR/labels.jsonl; hs::Error naming the file and line for anything malformed.
std::vector<LabelledCrop> read_labels(const std::filesystem::path& dir);
// An 8-bit RGB crop (CV_8UC3) as the landmark model's input: floats in [0, 1], R first.
std::vector<float> crop_input(const cv::Mat& rgb);
// DIR/crop.file, which must be 224 x 224, as the landmark model's input.
std::vector<float> read_crop_input(const std::filesystem::path& dir, const LabelledCrop& crop);

// Where the network is cut and what lies after it, found from the graph itself: hs::Error when
// the model's tail is not conv -> depthwise -> mean -> fully connected heads.
struct TailGraph {
  int cut = -1;            // tensor the frozen part ends in: the block's input [1, 7, 7, 192]
  int pooled = -1;         // the mean's output [1, 1152]
  // landmarks, presence, handedness, world: weights, biases, the fully connected outputs
  std::array<int, 4> head_w{-1, -1, -1, -1}, head_b{-1, -1, -1, -1}, head_out{-1, -1, -1, -1};
};
TailGraph find_tail(const nn::Model& model);

// The frozen network's outputs for a set of crops, with the base model's own outputs.
struct Features {
  torch::Tensor x;             // net: the crops [N, 3, 224, 224]; tail: [N, 192, 7, 7]; points, head: [N, 1152]
  torch::Tensor landmarks;     // base model's [N, 63]
  torch::Tensor presence, handedness;   // base model's logits [N]
  torch::Tensor world;         // base model's [N, 63]
  torch::Tensor target;        // [N, 21, 2] crop pixels (0 where unknown)
  torch::Tensor weight;        // [N, 21]: 1 visible, hidden_weight hidden, 0 unknown
};
struct TuneOptions;
// The targets: the crops' joint centres, or the base model's own points for the tips when
// `options.base_tips` (the weights: 1 seen, hidden_weight hidden, 0 unknown; base tips 1).
Features extract_features(const nn::Model& model, const std::filesystem::path& dir,
                          const std::vector<LabelledCrop>& crops, const TuneOptions& options, int threads);

struct TuneOptions {
  TailPart part = TailPart::kHead;
  int epochs = 40;
  int batch = 32;
  double learning_rate = 3e-4;    // Adam
  double to_base = 1e-2;          // L2-SP: weight of |theta - theta_base|^2, per parameter mean
  double huber_px = 3;            // the point loss is quadratic below this error, linear above
  double hidden_weight = 0.5;     // a hidden point's weight against a visible one's
  double z_weight = 0.1;          // depth distillation against the points' loss
  double distill_weight = 1;      // the other heads' distillation (tail)
  // Keep MediaPipe's fingertips instead of learning the crops' tip labels (the rig's tip nodes or,
  // `landmark_crops --tips skin`, the end of the distal axis on the skin). Off: a tip only gives
  // the distal phalanx its direction, and with MediaPipe's tip beside a moved DIP that direction
  // turned (the training hand's validation subjects: DIP MAE 15.4 deg with the base's tips
  // against 10.9 with the rig's; BENCHMARKS "Landmarks at the joints").
  bool base_tips = false;
  // net only: the same graph, data and losses from random weights (seeded; He-normal, each
  // residual branch's last convolution zero, the landmark biases at the crop's centre), with
  // no base weights to pull towards, so `to_base` is a plain weight decay: the ablation that
  // tells what MediaPipe's weights buy (issue 34).
  bool from_scratch = false;
  std::uint64_t seed = 1;
  void check() const;             // hs::UsageError naming the option
};
HS_DESCRIBE(TuneOptions, part, epochs, batch, learning_rate, to_base, huber_px, hidden_weight, z_weight,
            distill_weight, base_tips, from_scratch, seed)

// One op of the network up to the mean, as `tail` and `net` rebuild it: CONV_2D and DEPTHWISE_CONV_2D
// (padding SAME, no dilation, ReLU6 or no activation), ADD (no activation) and the MEAN over the
// image; weights and biases are the constant tensors behind them (past their DEQUANTIZE).
struct NetLayer {
  std::string op;
  std::vector<int> inputs;   // activation tensors
  int output = -1, weights = -1, bias = -1, stride = 1;
  bool relu6 = false;
  std::vector<int> freed;    // activations no later layer reads
};
// The layers from tensor `from` (the model's input for `net`, `graph.cut` for `tail`) to
// `graph.pooled`, in the graph's order; hs::Error naming the model and the op for anything else
// (an op reading what no earlier layer made, e.g. a skip connection from before the cut).
std::vector<NetLayer> net_layers(const nn::Model& model, const TailGraph& graph, int from);

// The trainable part, initialised with the model's weights.
class LandmarkTailImpl : public torch::nn::Module {
 public:
  LandmarkTailImpl(const nn::Model& model, const TailGraph& graph, TailPart part);
  struct Out {
    torch::Tensor landmarks, presence, handedness, world;   // [N, 63], logits [N], [N], [N, 63]
  };
  Out forward(const torch::Tensor& x);
  // The weights in the model's own layouts, keyed by the constant tensors they replace.
  std::map<int, std::vector<float>> constants() const;
  // sum over parameters of mean((theta - theta_base)^2)
  torch::Tensor distance_to_base() const;
  // Draws every trained weight afresh from torch's generator (TuneOptions::from_scratch) and
  // makes zero the base they are pulled towards; hs::UsageError unless the part is net.
  void start_from_scratch();

 private:
  TailPart part_;
  TailGraph graph_;
  std::array<torch::Tensor, 4> head_w_, head_b_;
  torch::Tensor points_a_, points_c_;   // points: landmarks = A (W x + b) + c
  std::vector<NetLayer> layers_;                // tail, net: up to the mean
  std::map<int, torch::Tensor> layer_w_;        // tail, net: by the constant tensor each replaces
  torch::Tensor pooled_by_layers(const torch::Tensor& x) const;
  std::vector<std::pair<torch::Tensor, torch::Tensor>> base_;   // (parameter, its base value)
};
TORCH_MODULE(LandmarkTail);

// The loss of a batch (mean over the batch), as trained.
torch::Tensor tune_loss(LandmarkTail& tail, const Features& data, const torch::Tensor& rows,
                        const TuneOptions& options);

struct EpochLoss {
  int epoch = 0;
  double train = 0, validate = 0;   // mean loss without the L2-SP term
};
// Adam over shuffled batches (the order from `seed`); the validation loss after each epoch.
// With `from_scratch` the tail's weights are drawn first, from the same seed.
std::vector<EpochLoss> tune(LandmarkTail& tail, const Features& train, const Features& validate,
                            const TuneOptions& options);

}  // namespace hs::finetune
