// landmark_crops OUT CAPTURE... [--seed S] [--copies N] [--shift F] [--scale F] [--rotation DEG]
//                [--tips node|skin] [--model full|lite]
// The training crops of synthetic captures (train/landmark_crops.h): OUT/crops/*.png and
// OUT/labels.jsonl, every capture's crops in the order given. A tool of the training, not of
// handsplatter.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <random>

#include "handsplatter/core/error.h"
#include "handsplatter/train/landmark_crops.h"

int main(int argc, char** argv) {
  std::filesystem::path out;
  std::vector<std::filesystem::path> captures;
  std::uint64_t seed = 1;
  std::string model = "full";
  hs::train::CropOptions options;
  CLI::App app{"Training crops of synthetic captures, labelled with the true joint centres", "landmark_crops"};
  app.add_option("out", out, "Output folder (crops/, labels.jsonl)")->required();
  app.add_option("captures", captures, "synth capture folders (images/, truth/)")->required()->check(CLI::ExistingDirectory);
  app.add_option("--seed", seed, "Seed of the jitter")->capture_default_str();
  app.add_option("--copies", options.copies, "Crops per detected hand, the first unjittered")->capture_default_str();
  app.add_option("--shift", options.shift, "Jitter of the centre, SD in rect sides")->capture_default_str();
  app.add_option("--scale", options.scale, "Jitter of the side, SD of its log")->capture_default_str();
  app.add_option("--rotation", options.rotation_deg, "Jitter of the rotation, SD in degrees")->capture_default_str();
  app.add_option("--tips", options.tips, "Fingertip labels: node (the rig's tip nodes) or skin (where the distal axis leaves the skin)")
      ->check(CLI::IsMember({"node", "skin"}))->capture_default_str();
  app.add_option("--model", model, "Palm and landmark models that frame the crops")
      ->check(CLI::IsMember({"full", "lite"}))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    options.check();
    hs::hands::HandLandmarkerOptions landmarker_options;
    landmarker_options.complexity = *hs::hands::model_complexity_from_name(model);
    hs::hands::HandLandmarker landmarker(landmarker_options);
    std::mt19937_64 rng(seed);
    std::vector<hs::train::LandmarkCrop> crops;
    for (const auto& capture : captures) {
      auto more = hs::train::capture_crops(capture, landmarker, options, rng);
      std::printf("%s: %zu crops\n", capture.string().c_str(), more.size());
      for (auto& c : more) crops.push_back(std::move(c));
    }
    hs::train::write_crops(crops, out, 0);
    std::printf("%zu crops in %s\n", crops.size(), out.string().c_str());
  } catch (const hs::UsageError& e) {
    std::fprintf(stderr, "landmark_crops: %s\n", e.what());
    return 2;
  } catch (const hs::Error& e) {
    std::fprintf(stderr, "landmark_crops: %s\n", e.what());
    return 1;
  }
  return 0;
}
