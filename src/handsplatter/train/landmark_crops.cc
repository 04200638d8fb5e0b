#include "handsplatter/train/landmark_crops.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/image.h"
#include "handsplatter/io/colmap_model.h"
#include "handsplatter/io/mesh_ply.h"
#include "handsplatter/synth/capture.h"
#include "handsplatter/synth/ray_mesh.h"

namespace hs::train {

void CropOptions::check() const {
  if (size < 16 || size > 1024) throw UsageError("the crop size must be 16-1024 pixels", "size");
  for (const auto& [value, name] : {std::pair{shift, "shift"}, std::pair{scale, "scale"},
                                    std::pair{rotation_deg, "rotation_deg"}}) {
    if (!(value >= 0) || !std::isfinite(value)) throw UsageError("a jitter SD must be finite and >= 0", name);
  }
  if (copies < 1) throw UsageError("at least one crop per hand", "copies");
  if (tips != "node" && tips != "skin") throw UsageError("the tips are node or skin, not '" + tips + "'", "tips");
}

std::array<double, 5> tip_extensions_mm(const std::vector<Eigen::Vector3d>& vertices,
                                        const std::vector<std::array<std::uint32_t, 3>>& faces,
                                        const std::array<Eigen::Vector3d, 21>& joints, const std::string& where) {
  static constexpr std::array<const char*, 5> kDigits = {"thumb", "index", "middle", "ring", "small"};
  std::array<double, 5> out{};
  for (int d = 0; d < 5; ++d) {
    const Eigen::Vector3d& dip = joints[4 * d + 3];
    const Eigen::Vector3d axis = joints[4 * d + 4] - dip;
    // Leaving faces only: a fist's fingertips sink into the palm, and its thumb crosses them.
    const auto t = nearest_hit(vertices, faces, dip, axis.normalized(), FaceSide::kLeaving);
    if (!t) throw Error(std::string("the ") + kDigits[d] + "'s distal axis meets no face of the mesh", where);
    out[d] = *t - axis.norm();
  }
  return out;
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
  const std::filesystem::path truth_dir = capture / "truth";
  const std::vector<TrueViewLandmarks> truth = read_true_landmarks(truth_dir / "landmarks2d.json");
  // With skin tips: each view's tips in image pixels, from its own pose and true camera.
  std::map<std::string, std::array<std::optional<Eigen::Vector2d>, 5>> skin_tips;
  if (options.tips == "skin") {
    const TrueJoints joints = read_true_joints(truth_dir);
    const TriangleMesh mesh = read_mesh_ply(truth_dir / "hand_mesh.ply");
    std::vector<Eigen::Vector3d> vertices(mesh.vertices.size());
    for (std::size_t k = 0; k < vertices.size(); ++k) vertices[k] = mesh.vertices[k].cast<double>();
    const auto extension = tip_extensions_mm(vertices, mesh.faces, joints.mean, (truth_dir / "hand_mesh.ply").string());
    const ColmapModel cameras = read_colmap_model(truth_dir);
    for (const auto& [id, image] : cameras.images) {
      const auto& points = joints.view(image.name);
      const Camera& camera = cameras.cameras.at(image.camera_id);
      auto& tips = skin_tips[image.name];  // a view whose tips are all behind the camera has none
      for (int d = 0; d < 5; ++d) {
        const Eigen::Vector3d axis = (points[4 * d + 4] - points[4 * d + 3]).normalized();
        const Eigen::Vector3d in_cam = image.cam_from_world * (points[4 * d + 4] + extension[d] * axis);
        if (in_cam.z() > 0) tips[d] = camera.img_from_cam(in_cam);
      }
    }
  }
  std::vector<LandmarkCrop> crops;
  std::vector<float> tensor(static_cast<std::size_t>(options.size) * options.size * 3);
  for (const TrueViewLandmarks& view : truth) {
    const cv::Mat rgb = read_image_rgb(capture / "images" / view.image);
    const std::vector<hands::Hand> found = landmarker.detect(rgb);
    if (found.empty()) continue;
    const hands::RotatedRect detected = hands::roi_from_rect(found.front().roi, rgb.cols, rgb.rows);
    auto pixels = view.pixels;
    if (options.tips == "skin") {
      const auto it = skin_tips.find(view.image);
      if (it == skin_tips.end()) throw Error("no true camera for " + view.image, truth_dir.string());
      for (int d = 0; d < 5; ++d) pixels[4 * d + 4] = it->second[d];
    }
    for (int copy = 0; copy < options.copies; ++copy) {
      LandmarkCrop crop;
      crop.capture = capture.filename().string();
      crop.image = view.image;
      crop.roi = copy == 0 ? detected : jitter_roi(detected, options, rng);
      hands::crop_to_tensor(rgb, crop.roi, options.size, options.size,
                            hands::BorderMode::kReplicate, tensor);
      hands::tensor_image(tensor, options.size, options.size).convertTo(crop.rgb, CV_8UC3, 255.0);
      for (int l = 0; l < 21; ++l) {
        if (!pixels[l]) continue;
        crop.known[l] = true;
        crop.xy[l] = image_to_crop(crop.roi, options.size, *pixels[l]);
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
