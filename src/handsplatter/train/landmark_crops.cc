#include "handsplatter/train/landmark_crops.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/image.h"
#include "handsplatter/synth/capture.h"

namespace hs::train {

void CropOptions::check() const {
  if (size < 16 || size > 1024) throw UsageError("the crop size must be 16-1024 pixels", "size");
  for (const auto& [value, name] : {std::pair{shift, "shift"}, std::pair{scale, "scale"},
                                    std::pair{rotation_deg, "rotation_deg"}}) {
    if (!(value >= 0) || !std::isfinite(value)) throw UsageError("a jitter SD must be finite and >= 0", name);
  }
  if (copies < 1) throw UsageError("at least one crop per hand", "copies");
}

Eigen::Vector2d image_to_crop(const hands::RotatedRect& roi, int size, const Eigen::Vector2d& pixel) {
  // crop_to_tensor samples crop position u (continuous, corner origin) at
  // centre + R(rotation) * ((u / size - 0.5) * side): invert it.
  const double c = std::cos(roi.rotation), s = std::sin(roi.rotation);
  const Eigen::Vector2d d = pixel - Eigen::Vector2d(roi.center_x, roi.center_y);
  const double lx = c * d.x() + s * d.y(), ly = -s * d.x() + c * d.y();
  return {(lx / roi.width + 0.5) * size, (ly / roi.height + 0.5) * size};
}

hands::RotatedRect jitter_roi(const hands::RotatedRect& roi, const CropOptions& options,
                              std::mt19937_64& rng) {
  std::normal_distribution<double> unit(0, 1);
  // In braces: the order of the draws is fixed (docs/ARCHITECTURE.md, random draws).
  const std::array<double, 4> z{unit(rng), unit(rng), unit(rng), unit(rng)};
  hands::RotatedRect out = roi;
  const double c = std::cos(roi.rotation), s = std::sin(roi.rotation);
  const double dx = z[0] * options.shift * roi.width, dy = z[1] * options.shift * roi.height;
  out.center_x = static_cast<float>(roi.center_x + c * dx - s * dy);
  out.center_y = static_cast<float>(roi.center_y + s * dx + c * dy);
  const double factor = std::exp(z[2] * options.scale);
  out.width = static_cast<float>(roi.width * factor);
  out.height = static_cast<float>(roi.height * factor);
  out.rotation = static_cast<float>(roi.rotation + z[3] * options.rotation_deg * std::numbers::pi / 180);
  return out;
}

std::vector<LandmarkCrop> capture_crops(const std::filesystem::path& capture,
                                        hands::HandLandmarker& landmarker,
                                        const CropOptions& options, std::mt19937_64& rng) {
  options.check();
  const std::vector<TrueViewLandmarks> truth =
      read_true_landmarks(capture / "truth" / "landmarks2d.json");
  std::vector<LandmarkCrop> crops;
  std::vector<float> tensor(static_cast<std::size_t>(options.size) * options.size * 3);
  for (const TrueViewLandmarks& view : truth) {
    const cv::Mat rgb = read_image_rgb(capture / "images" / view.image);
    const std::vector<hands::Hand> found = landmarker.detect(rgb);
    if (found.empty()) continue;
    const hands::RotatedRect detected = hands::roi_from_rect(found.front().roi, rgb.cols, rgb.rows);
    for (int copy = 0; copy < options.copies; ++copy) {
      LandmarkCrop crop;
      crop.capture = capture.filename().string();
      crop.image = view.image;
      crop.roi = copy == 0 ? detected : jitter_roi(detected, options, rng);
      hands::crop_to_tensor(rgb, crop.roi, options.size, options.size,
                            hands::BorderMode::kReplicate, tensor);
      hands::tensor_image(tensor, options.size, options.size).convertTo(crop.rgb, CV_8UC3, 255.0);
      for (int l = 0; l < 21; ++l) {
        if (!view.pixels[l]) continue;
        crop.known[l] = true;
        crop.xy[l] = image_to_crop(crop.roi, options.size, *view.pixels[l]);
        // The truth's occlusion already holds a point outside the image (synth/capture.h).
        crop.visible[l] = !view.occluded[l];
      }
      crops.push_back(std::move(crop));
    }
  }
  return crops;
}

void write_crops(const std::vector<LandmarkCrop>& crops, const std::filesystem::path& out, int first) {
  std::error_code ec;
  std::filesystem::create_directories(out / "crops", ec);
  if (ec) throw Error("cannot create the folder (" + ec.message() + ")", (out / "crops").string());
  std::string lines;
  for (std::size_t k = 0; k < crops.size(); ++k) {
    const LandmarkCrop& c = crops[k];
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", first + static_cast<int>(k));
    cv::Mat bgr;
    cv::cvtColor(c.rgb, bgr, cv::COLOR_RGB2BGR);
    const std::filesystem::path file = out / "crops" / name;
    if (!cv::imwrite(file.string(), bgr)) throw Error("cannot write the crop", file.string());
    nlohmann::json points = nlohmann::json::array();
    for (int l = 0; l < 21; ++l) {
      points.push_back(c.known[l] ? nlohmann::json::array({c.xy[l].x(), c.xy[l].y()}) : nlohmann::json());
    }
    nlohmann::json line = {{"file", std::string("crops/") + name}, {"capture", c.capture},
                           {"image", c.image},
                           {"roi", {c.roi.center_x, c.roi.center_y, c.roi.width, c.roi.height, c.roi.rotation}},
                           {"xy", points}, {"visible", c.visible}};
    lines += line.dump() + "\n";
  }
  write_text_atomic(out / "labels.jsonl", lines);
}

}  // namespace hs::train
