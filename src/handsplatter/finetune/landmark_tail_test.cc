// The torch tail against the independent reference, our interpreter running the whole .tflite:
// the same outputs from the same features for both parts; its gradient against central
// differences; the write-back run by the interpreter gives what torch computed; training moves
// the points to shifted targets; malformed labels are errors naming the line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <opencv2/imgproc.hpp>

#include "handsplatter/core/assets.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/core/testing/test_data.h"
#include "handsplatter/finetune/crop_errors.h"
#include "handsplatter/finetune/landmark_tail.h"

namespace hs::finetune {
namespace {

namespace fs = std::filesystem;

// Crops of a real hand photo (the square round its middle, turned and mirrored), labelled with
// the base model's own points moved by (dx, dy).
fs::path make_crops(const std::string& name, const nn::Model& base, double dx, double dy) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir / "crops");
  const cv::Mat rgb = read_image_rgb(testdata::mediapipe("hand_640x427.jpg"));
  const int side = std::min(rgb.cols, rgb.rows);
  cv::Mat square;
  cv::resize(rgb(cv::Rect((rgb.cols - side) / 2, (rgb.rows - side) / 2, side, side)), square, {224, 224}, 0, 0, cv::INTER_AREA);
  nn::Interpreter interpreter(base, 1);
  interpreter.prepare();
  std::ofstream labels(dir / "labels.jsonl");
  for (int i = 0; i < 6; ++i) {
    cv::Mat crop = square.clone();
    if (i % 2) cv::flip(crop, crop, 1);
    for (int r = 0; r < i / 2; ++r) cv::rotate(crop, crop, cv::ROTATE_90_CLOCKWISE);
    const std::string file = "crops/" + std::to_string(i) + ".png";
    write_image(dir / file, crop);
    const std::vector<float> input = crop_input(crop);
    std::copy(input.begin(), input.end(), interpreter.input(0).data.begin());
    interpreter.invoke();
    const auto p = interpreter.output("Identity").data;
    nlohmann::json xy = nlohmann::json::array(), visible = nlohmann::json::array();
    for (int l = 0; l < 21; ++l) {
      xy.push_back({p[static_cast<std::size_t>(3 * l)] + dx, p[static_cast<std::size_t>(3 * l + 1)] + dy});
      visible.push_back(l % 3 != 0);
    }
    labels << nlohmann::json{{"file", file}, {"capture", "photo"}, {"image", "hand_640x427.jpg"},
                             {"roi", {112, 112, 448, 448, 0}}, {"xy", xy}, {"visible", visible}}.dump()
           << "\n";
  }
  return dir;
}

// The loss's gradient against central differences (step h) at three entries (first, a third
// in, last) of every trained parameter `check` names; returns how many entries it checked.
int check_gradient(LandmarkTail& tail, const Features& f, const torch::Tensor& rows, const TuneOptions& options,
                   double h, const std::function<bool(const std::string&)>& check) {
  tail->zero_grad();
  tune_loss(tail, f, rows, options).backward();
  int checked = 0;
  for (auto& p : tail->named_parameters()) {
    if (!p.value().requires_grad() || !check(p.key())) continue;
    torch::Tensor flat = p.value().view({-1});
    for (std::int64_t i : {std::int64_t{0}, flat.size(0) / 3, flat.size(0) - 1}) {
      const double analytic = p.value().grad().view({-1})[i].item<double>();
      double at[2];
      for (int s = 0; s < 2; ++s) {
        torch::NoGradGuard no_grad;
        const double old = flat[i].item<double>();
        flat[i] = old + (s ? -h : h);
        at[s] = tune_loss(tail, f, rows, options).item<double>();
        flat[i] = old;
      }
      const double numeric = (at[0] - at[1]) / (2 * h);
      EXPECT_NEAR(analytic, numeric, 1e-5 + 1e-3 * std::abs(numeric)) << p.key() << "[" << i << "]";
      ++checked;
    }
  }
  return checked;
}

class LandmarkTailTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(testdata::mediapipe("hand_640x427.jpg"))) GTEST_SKIP() << "no test photo";
    torch::set_num_threads(1);
  }
  const nn::Model base = nn::Model::load(asset_path("hand_landmark_full.tflite"));
};

TEST_F(LandmarkTailTest, TorchTailReproducesTheInterpreter) {
  const fs::path dir = make_crops("hs_finetune_same", base, 0, 0);
  const auto crops = read_labels(dir);
  ASSERT_EQ(crops.size(), 6u);
  for (TailPart part : {TailPart::kPoints, TailPart::kHead, TailPart::kTail, TailPart::kNet}) {
    SCOPED_TRACE(std::string(tail_part_name(part)));
    const Features f = extract_features(base, dir, crops, TuneOptions{.part = part}, 1);
    LandmarkTail tail(base, find_tail(base), part);
    torch::NoGradGuard no_grad;
    const auto out = tail->forward(f.x);
    EXPECT_LT((out.landmarks - f.landmarks).abs().max().item<double>(), 2e-3);
    EXPECT_LT((out.presence - f.presence).abs().max().item<double>(), 1e-4);
    EXPECT_LT((out.handedness - f.handedness).abs().max().item<double>(), 1e-4);
    EXPECT_LT((out.world - f.world).abs().max().item<double>(), 1e-5);
    // The labels are the base's own points: the untrained loss is z-free and tiny.
    EXPECT_LT(tune_loss(tail, f, torch::arange(6), TuneOptions{.part = part}).item<double>(), 1e-3);
  }
}

TEST_F(LandmarkTailTest, GradientMatchesCentralDifferences) {
  const fs::path dir = make_crops("hs_finetune_grad", base, 4, -3);
  const auto crops = read_labels(dir);
  // The tail (12 trained tensors) and the points' correction (A and c), three entries each.
  for (const auto& [part, tensors] : {std::pair{TailPart::kTail, 12}, std::pair{TailPart::kPoints, 2}}) {
    SCOPED_TRACE(std::string(tail_part_name(part)));
    Features f = extract_features(base, dir, crops, TuneOptions{.part = part, .base_tips = false}, 1);
    for (torch::Tensor* t : {&f.x, &f.landmarks, &f.presence, &f.handedness, &f.world, &f.target, &f.weight}) {
      *t = t->to(torch::kFloat64);
    }
    LandmarkTail tail(base, find_tail(base), part);
    tail->to(torch::kFloat64);
    const TuneOptions options{.part = part, .huber_px = 3, .base_tips = false};
    const torch::Tensor rows = torch::arange(6);
    const int checked = check_gradient(tail, f, rows, options, 1e-5, [](const std::string&) { return true; });
    EXPECT_EQ(checked, 3 * tensors);
  }
}

TEST_F(LandmarkTailTest, WholeNetworkGradientMatchesCentralDifferences) {
  // The whole network (every layer from the pixels) in double precision on two crops: three
  // entries each of the first convolution, a depthwise one at each stride, a projection feeding
  // an addition and the landmark head. The step is small because thousands of ReLU6 units lie
  // between a first layer's weight and the loss, and a larger one moves some across a kink.
  const fs::path dir = make_crops("hs_finetune_net_grad", base, 4, -3);
  const auto crops = read_labels(dir);
  const TuneOptions options{.part = TailPart::kNet, .huber_px = 3, .base_tips = false};
  Features f = extract_features(base, dir, crops, options, 1);
  for (torch::Tensor* t : {&f.x, &f.landmarks, &f.presence, &f.handedness, &f.world, &f.target, &f.weight}) {
    *t = t->to(torch::kFloat64);
  }
  const TailGraph graph = find_tail(base);
  const std::vector<NetLayer> layers = net_layers(base, graph, base.inputs()[0]);
  ASSERT_EQ(layers.size(), 57u);   // 31 convolutions, 16 depthwise, 9 additions, the mean
  // The tail is the same rebuild from the cut: the expansion, the depthwise and the mean.
  const std::vector<NetLayer> tail_layers = net_layers(base, graph, graph.cut);
  ASSERT_EQ(tail_layers.size(), 3u);
  EXPECT_EQ(tail_layers[0].weights, layers[layers.size() - 3].weights);
  auto expect_error = [&](const TailGraph& g, int from, const std::string& what) {
    try {
      net_layers(base, g, from);
      ADD_FAILURE() << "no error for " << what;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  TailGraph elsewhere = graph;
  elsewhere.pooled = base.inputs()[0];   // a graph whose mean is not where the heads read
  expect_error(elsewhere, base.inputs()[0], "(MEAN");
  // Cut inside a residual block, the addition reads a skip connection from before the cut.
  const auto add = std::find_if(layers.begin(), layers.end(), [](const NetLayer& l) { return l.op == "ADD"; });
  ASSERT_NE(add, layers.end());
  expect_error(graph, std::prev(add)->inputs[0], "an input no earlier layer made");
  std::set<std::string> chosen = {"landmarks_w"};
  int depthwise = 0;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const NetLayer& l = layers[i];
    if (i == 0) chosen.insert("w" + std::to_string(l.weights));
    if (l.op == "DEPTHWISE_CONV_2D" && (depthwise++ == 0 || (l.stride == 2 && depthwise > 5))) {
      chosen.insert("w" + std::to_string(l.weights));
    }
    if (l.op == "ADD" && i > 0 && layers[i - 1].op == "CONV_2D" && chosen.size() < 6) {
      chosen.insert("w" + std::to_string(layers[i - 1].weights));
    }
  }
  LandmarkTail tail(base, find_tail(base), TailPart::kNet);
  tail->to(torch::kFloat64);
  const torch::Tensor rows = torch::arange(2);
  const int checked = check_gradient(tail, f, rows, options, 1e-7,
                                     [&](const std::string& name) { return chosen.count(name) > 0; });
  EXPECT_EQ(checked, 3 * static_cast<int>(chosen.size()));
  EXPECT_GE(chosen.size(), 5u);
}

TEST_F(LandmarkTailTest, WholeNetworkWriteBackRunsAsTrained) {
  const fs::path dir = make_crops("hs_finetune_net_train", base, 4, -3);
  const auto crops = read_labels(dir);
  const TuneOptions options{.part = TailPart::kNet, .epochs = 3, .batch = 3, .learning_rate = 1e-4, .to_base = 0,
                            .base_tips = false};
  const Features f = extract_features(base, dir, crops, options, 1);
  LandmarkTail tail(base, find_tail(base), TailPart::kNet);
  const auto history = tune(tail, f, f, options);
  ASSERT_EQ(history.size(), 3u);
  EXPECT_LT(history.back().train, history.front().train);
  // Every layer's weights and biases and all four heads are written back, and the same seed
  // trains the same weights.
  const auto constants = tail->constants();
  EXPECT_EQ(constants.size(), 2u * (31 + 16) + 8);
  LandmarkTail again(base, find_tail(base), TailPart::kNet);
  tune(again, f, f, options);
  EXPECT_TRUE(again->constants() == constants);
  const nn::Model tuned = nn::Model::from_bytes(base.with_constants(tail->constants()), "tuned.tflite");
  nn::Interpreter interpreter(tuned, 1);
  interpreter.prepare();
  torch::NoGradGuard no_grad;
  for (int c : {0, 5}) {
    const std::vector<float> input = read_crop_input(dir, crops[static_cast<std::size_t>(c)]);
    std::copy(input.begin(), input.end(), interpreter.input(0).data.begin());
    interpreter.invoke();
    const auto out = tail->forward(f.x.slice(0, c, c + 1));
    // float16 weights against torch's float32 through every layer
    for (int k = 0; k < 63; ++k) {
      EXPECT_NEAR(interpreter.output("Identity").data[static_cast<std::size_t>(k)], out.landmarks[0][k].item<float>(), 0.5) << k;
    }
    EXPECT_NEAR(interpreter.output("Identity_1").data[0], 1 / (1 + std::exp(-out.presence[0].item<double>())), 1e-2);
  }
}

TEST_F(LandmarkTailTest, FromScratchDrawsEveryWeightAfreshAndTrains) {
  const fs::path dir = make_crops("hs_finetune_scratch", base, 4, -3);
  const auto crops = read_labels(dir);
  const TuneOptions options{.part = TailPart::kNet, .epochs = 2, .batch = 3, .learning_rate = 1e-3,
                            .base_tips = false, .from_scratch = true};
  const Features f = extract_features(base, dir, crops, options, 1);
  LandmarkTail tail(base, find_tail(base), TailPart::kNet);
  const auto before = tail->constants();
  torch::manual_seed(5);
  tail->start_from_scratch();
  const auto drawn = tail->constants();
  ASSERT_EQ(drawn.size(), before.size());
  // No tensor keeps MediaPipe's values; the nine additions' branches start at zero; the pull
  // is towards zero, i.e. the weights' own mean square.
  for (const auto& [tensor, values] : drawn) EXPECT_NE(values, before.at(tensor)) << tensor;
  int zero = 0;
  for (const NetLayer& l : net_layers(base, find_tail(base), base.inputs()[0])) {
    if (l.weights < 0) continue;
    const auto& w = drawn.at(l.weights);
    zero += std::all_of(w.begin(), w.end(), [](float v) { return v == 0; }) ? 1 : 0;
  }
  EXPECT_EQ(zero, 9);
  torch::Tensor squares = torch::zeros({});
  for (const auto& p : tail->parameters()) squares = squares + p.pow(2).mean();
  EXPECT_NEAR(tail->distance_to_base().item<double>(), squares.item<double>(), 1e-6);
  // Seeded: the same options train the same weights, another seed others.
  const auto history = tune(tail, f, f, options);
  EXPECT_LT(history.back().train, history.front().train);
  LandmarkTail again(base, find_tail(base), TailPart::kNet), other(base, find_tail(base), TailPart::kNet);
  tune(again, f, f, options);
  TuneOptions seeded = options;
  seeded.seed = 2;
  tune(other, f, f, seeded);
  EXPECT_TRUE(again->constants() == tail->constants());
  EXPECT_FALSE(other->constants() == tail->constants());
  LandmarkTail head(base, find_tail(base), TailPart::kHead);
  EXPECT_THROW(head->start_from_scratch(), UsageError);
  TuneOptions wrong = options;
  wrong.part = TailPart::kHead;
  EXPECT_THROW(wrong.check(), UsageError);
}

TEST_F(LandmarkTailTest, TrainingMovesThePointsAndTheWriteBackRunsAsTrained) {
  // Targets 4 px right and 3 px up of what the base says: the head, and the points' own
  // correction, can learn that exactly.
  const fs::path dir = make_crops("hs_finetune_train", base, 4, -3);
  const auto crops = read_labels(dir);
  for (TailPart part : {TailPart::kHead, TailPart::kPoints}) {
    SCOPED_TRACE(std::string(tail_part_name(part)));
    const TuneOptions options{.part = part, .epochs = 150, .batch = 6, .learning_rate = 1e-3, .to_base = 0,
                              .base_tips = false};
    const Features f = extract_features(base, dir, crops, options, 1);
    LandmarkTail tail(base, find_tail(base), part);
    const auto history = tune(tail, f, f, options);
    ASSERT_EQ(history.size(), 150u);
    EXPECT_LT(history.back().train, 0.2 * history.front().train);

    const nn::Model tuned = nn::Model::from_bytes(base.with_constants(tail->constants()), "tuned.tflite");
    const auto base_errors = summarize(crop_errors(base, dir, crops, 1));
    const auto tuned_errors = summarize(crop_errors(tuned, dir, crops, 1));
    EXPECT_NEAR(base_errors["all"]["visible"]["median_crop_px"].get<double>(), 5.0, 0.01);
    EXPECT_LT(tuned_errors["all"]["visible"]["median_crop_px"].get<double>(), 1.0);
    // The interpreter on the written model gives what torch computes (float16 weights apart).
    nn::Interpreter interpreter(tuned, 1);
    interpreter.prepare();
    const std::vector<float> input = read_crop_input(dir, crops[0]);
    std::copy(input.begin(), input.end(), interpreter.input(0).data.begin());
    interpreter.invoke();
    torch::NoGradGuard no_grad;
    const torch::Tensor want = tail->forward(f.x.slice(0, 0, 1)).landmarks[0];
    for (int k = 0; k < 63; ++k) {
      EXPECT_NEAR(interpreter.output("Identity").data[static_cast<std::size_t>(k)], want[k].item<float>(), 0.05) << k;
    }
    // The other heads were not trained and are the base's bytes.
    EXPECT_EQ(tail->constants().size(), 2u);
  }
}

TEST(Labels, MalformedLinesAreErrorsNamingTheLine) {
  const fs::path dir = fs::temp_directory_path() / "hs_finetune_labels";
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto expect_error = [&](const std::string& text, const std::string& what) {
    std::ofstream(dir / "labels.jsonl") << text;
    try {
      read_labels(dir);
      ADD_FAILURE() << "no error for " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  auto line = [](const std::string& file, int points) {
    nlohmann::json xy = nlohmann::json::array(), visible = nlohmann::json::array();
    for (int l = 0; l < points; ++l) {
      xy.push_back(l == 3 ? nlohmann::json() : nlohmann::json{1.0 * l, 2.0});
      visible.push_back(true);
    }
    return nlohmann::json{{"file", file}, {"capture", "c"}, {"image", "i"}, {"roi", {1, 2, 3, 4, 0}},
                          {"xy", xy}, {"visible", visible}}.dump() + "\n";
  };
  std::ofstream(dir / "labels.jsonl") << line("crops/0.png", 21);
  const auto one = read_labels(dir);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_FALSE(one[0].known[3]);
  EXPECT_TRUE(one[0].known[4]);
  EXPECT_EQ(one[0].xy[8], 4.0);
  expect_error("{\n", "line 1");
  expect_error(R"({"file":"a.png"})" "\n", "line 1");
  expect_error(line("crops/0.png", 21) + line("../x.png", 21), "line 2");
  expect_error(line("crops/0.png", 20), "21 entries");
  expect_error("", "no crops");
  EXPECT_THROW(read_labels(fs::temp_directory_path() / "hs_finetune_no_such_folder"), Error);
}

}  // namespace
}  // namespace hs::finetune
