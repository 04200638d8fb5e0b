// tune_landmarks --train DIR... --validate DIR... --out MODEL.tflite [--part points|head|tail|net] [--report R.json]
// Fine-tunes MediaPipe's full landmark model to put its 21 points at the joint centres of
// labelled crops (landmark_crops' output; finetune/landmark_tail.h), writes the tuned .tflite and
// reports the crop errors of the base and the tuned model on the validation crops.
// landmark_errors MODEL DIR... [--json R.json]: the crop errors of any model (hand B's figures).
// Tools of the training, not of handsplatter.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <torch/torch.h>

#include "handsplatter/core/assets.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/log.h"
#include "handsplatter/finetune/crop_errors.h"
#include "handsplatter/finetune/landmark_tail.h"

namespace {

namespace ft = hs::finetune;

ft::Features features_of(const hs::nn::Model& base, const std::vector<std::filesystem::path>& dirs,
                         const ft::TuneOptions& options, int threads) {
  std::vector<ft::Features> parts;
  for (const auto& dir : dirs) {
    parts.push_back(ft::extract_features(base, dir, ft::read_labels(dir), options, threads));
    std::printf("%s: %lld crops\n", dir.string().c_str(), static_cast<long long>(parts.back().x.size(0)));
  }
  auto cat = [&](torch::Tensor ft::Features::*member) {
    std::vector<torch::Tensor> t;
    for (const auto& p : parts) t.push_back(p.*member);
    return torch::cat(t);
  };
  ft::Features f;
  for (auto member : {&ft::Features::x, &ft::Features::landmarks, &ft::Features::presence, &ft::Features::handedness,
                      &ft::Features::world, &ft::Features::target, &ft::Features::weight}) {
    f.*member = cat(member);
  }
  return f;
}

nlohmann::json errors_of(const hs::nn::Model& model, const std::vector<std::filesystem::path>& dirs, int threads) {
  std::vector<ft::PointError> all;
  for (const auto& dir : dirs) {
    auto e = ft::crop_errors(model, dir, ft::read_labels(dir), threads);
    all.insert(all.end(), e.begin(), e.end());
  }
  return ft::summarize(all);
}

void print_errors(const char* title, const nlohmann::json& s) {
  std::printf("%s: median error in the view's pixels (crop pixels), seen / hidden\n", title);
  // "all", then each kind in landmark order (landmarks 0-8 name the nine kinds).
  for (int l = -1; l <= 8; ++l) {
    const std::string kind = l < 0 ? "all" : ft::landmark_kind(l);
    if (!s.contains(kind)) continue;
    std::printf("  %-11s", kind.c_str());
    for (const char* seen : {"visible", "hidden"}) {
      const auto& c = s[kind][seen];
      if (c.contains("median_image_px")) {
        std::printf("  %6.1f (%5.1f) n=%-6d", c["median_image_px"].get<double>(), c["median_crop_px"].get<double>(), c["n"].get<int>());
      } else {
        std::printf("  %6s  %5s  n=%-6d", "-", "", c["n"].get<int>());
      }
    }
    std::printf("\n");
  }
}

int tune_main(int argc, char** argv) {
  std::vector<std::filesystem::path> train, validate;
  std::filesystem::path out, report, base_path;
  int threads = 2;
  ft::TuneOptions options;
  std::string part = "head";
  CLI::App app{"Fine-tune the landmark model's tail to put its points at the joint centres", "tune_landmarks"};
  app.add_option("--train", train, "Crop folders to train on (labels.jsonl, crops/)")->required()->check(CLI::ExistingDirectory);
  app.add_option("--validate", validate, "Crop folders to validate on (other subjects of the same hand)")->check(CLI::ExistingDirectory);
  app.add_option("--out", out, "The tuned model (.tflite)")->required();
  app.add_option("--report", report, "A JSON report: options, losses, crop errors");
  app.add_option("--base", base_path, "The model to start from (default: the assets' hand_landmark_full.tflite)");
  app.add_option("--part", part,
                 "What to train: points (an affine correction of MediaPipe's points from the points alone), head (the "
                 "landmark head), tail (the last block and every head) or net (the whole network)")
      ->check(CLI::IsMember({"points", "head", "tail", "net"}))->capture_default_str();
  app.add_option("--epochs", options.epochs)->capture_default_str();
  app.add_option("--batch", options.batch)->capture_default_str();
  app.add_option("--learning-rate", options.learning_rate)->capture_default_str();
  app.add_option("--to-base", options.to_base, "L2-SP weight towards the base weights")->capture_default_str();
  app.add_option("--huber-px", options.huber_px)->capture_default_str();
  app.add_option("--hidden-weight", options.hidden_weight)->capture_default_str();
  app.add_option("--z-weight", options.z_weight)->capture_default_str();
  app.add_option("--distill-weight", options.distill_weight)->capture_default_str();
  app.add_option("--base-tips", options.base_tips, "Keep the base model's fingertips (true) instead of training the crops' tip labels (false)")->capture_default_str();
  app.add_flag("--from-scratch", options.from_scratch,
               "Train the whole network (--part net) from random weights instead of MediaPipe's: the ablation");
  app.add_option("--seed", options.seed)->capture_default_str();
  app.add_option("--threads", threads)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  options.part = *ft::tail_part_from_name(part);
  options.check();
  torch::set_num_threads(threads);
  const auto start = std::chrono::steady_clock::now();
  const hs::nn::Model base = hs::nn::Model::load(base_path.empty() ? hs::asset_path("hand_landmark_full.tflite") : base_path);
  const ft::Features train_set = features_of(base, train, options, threads);
  const ft::Features validate_set = validate.empty() ? ft::Features{} : features_of(base, validate, options, threads);
  ft::LandmarkTail tail(base, ft::find_tail(base), options.part);
  const auto history = ft::tune(tail, train_set, validate_set, options);
  const std::vector<std::uint8_t> bytes = base.with_constants(tail->constants());
  hs::write_file_atomic(out, [&](std::ostream& o) { o.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("wrote %s (sha256 %s) after %.0f s\n", out.string().c_str(), hs::sha256_hex(out).c_str(), seconds);

  nlohmann::json r = {{"options", options}, {"threads", threads}, {"train", nlohmann::json::array()},
                      {"validate", nlohmann::json::array()}, {"seconds", seconds}, {"sha256", hs::sha256_hex(out)}};
  for (const auto& d : train) r["train"].push_back(d.string());
  for (const auto& d : validate) r["validate"].push_back(d.string());
  for (const auto& e : history) r["history"].push_back({{"epoch", e.epoch}, {"train", e.train}, {"validate", e.validate}});
  if (!validate.empty()) {
    const hs::nn::Model tuned = hs::nn::Model::load(out);
    r["validate_errors"] = {{"base", errors_of(base, validate, threads)}, {"tuned", errors_of(tuned, validate, threads)}};
    print_errors("base, validation crops", r["validate_errors"]["base"]);
    print_errors("tuned, validation crops", r["validate_errors"]["tuned"]);
  }
  if (!report.empty()) hs::write_text_atomic(report, r.dump(1) + "\n");
  return 0;
}

int errors_main(int argc, char** argv) {
  std::filesystem::path model_path, json;
  std::vector<std::filesystem::path> dirs;
  int threads = 2;
  CLI::App app{"Crop errors of a landmark model against the true joint centres", "landmark_errors"};
  app.add_option("model", model_path, "A landmark .tflite")->required()->check(CLI::ExistingFile);
  app.add_option("crops", dirs, "Crop folders (labels.jsonl, crops/)")->required()->check(CLI::ExistingDirectory);
  app.add_option("--json", json, "Write the summary as JSON");
  app.add_option("--threads", threads)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const nlohmann::json s = errors_of(hs::nn::Model::load(model_path), dirs, threads);
  print_errors(model_path.filename().string().c_str(), s);
  if (!json.empty()) hs::write_text_atomic(json, s.dump(1) + "\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string name = std::filesystem::path(argv[0]).filename().string();
  try {
    return name == "landmark_errors" ? errors_main(argc, argv) : tune_main(argc, argv);
  } catch (const hs::UsageError& e) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 2;
  } catch (const hs::Error& e) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 1;
  } catch (const c10::Error& e) {
    std::fprintf(stderr, "%s: torch: %s\n", name.c_str(), e.what_without_backtrace());
    return 1;
  }
}
