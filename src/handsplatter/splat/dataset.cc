#include "handsplatter/splat/dataset.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/io/colmap_model.h"

namespace hs::splat {
namespace {

std::filesystem::path find_mask(const std::filesystem::path& folder, const std::string& name) {
  const std::filesystem::path same = folder / name;
  if (std::filesystem::exists(same)) return same;
  std::filesystem::path png = folder / std::filesystem::path(name).filename();
  png.replace_extension(".png");
  if (std::filesystem::exists(png)) return png;
  throw Error("no mask for image " + name, folder.string());
}

}  // namespace

Dataset load_dataset(const DatasetPaths& paths, int max_size) {
  if (max_size < 16) throw UsageError("the training image size must be at least 16 pixels", std::to_string(max_size));
  const ColmapModel model = read_colmap_model(paths.colmap);
  Dataset data;
  std::vector<const ColmapImage*> images;
  for (const auto& [id, image] : model.images) images.push_back(&image);
  std::sort(images.begin(), images.end(),
            [](const ColmapImage* a, const ColmapImage* b) { return a->name < b->name; });
  for (const ColmapImage* image : images) {
    const auto camera = model.cameras.find(image->camera_id);
    const std::string where = (paths.colmap / "images").string() + " image " + image->name;
    if (camera == model.cameras.end()) throw Error("image refers to a missing camera", where);
    Frame frame;
    frame.name = image->name;
    View view = make_view(camera->second, image->cam_from_world, where);
    const std::filesystem::path file = paths.images / image->name;
    frame.rgb = read_image_rgb(file);
    const double camera_aspect = static_cast<double>(view.width) / view.height;
    const double image_aspect = static_cast<double>(frame.rgb.cols) / frame.rgb.rows;
    if (std::abs(camera_aspect - image_aspect) > 0.01 * camera_aspect) {
      throw Error("image is " + std::to_string(frame.rgb.cols) + "x" + std::to_string(frame.rgb.rows) +
                      " but its camera is " + std::to_string(view.width) + "x" + std::to_string(view.height),
                  file.string());
    }
    if (paths.masks) frame.mask = read_mask(find_mask(*paths.masks, image->name));
    const double scale = std::min(1.0, static_cast<double>(max_size) / std::max(frame.rgb.cols, frame.rgb.rows));
    const int width = std::max(1, static_cast<int>(std::lround(frame.rgb.cols * scale)));
    const int height = std::max(1, static_cast<int>(std::lround(frame.rgb.rows * scale)));
    if (width != frame.rgb.cols || height != frame.rgb.rows) {
      cv::resize(frame.rgb, frame.rgb, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    }
    if (!frame.mask.empty() && (frame.mask.cols != width || frame.mask.rows != height)) {
      cv::resize(frame.mask, frame.mask, cv::Size(width, height), 0, 0, cv::INTER_AREA);
      cv::threshold(frame.mask, frame.mask, 127, 255, cv::THRESH_BINARY);
    }
    frame.view = view.resized(width, height);
    data.frames.push_back(std::move(frame));
  }
  if (data.frames.empty()) throw Error("the COLMAP model has no images", paths.colmap.string());
  for (const auto& [id, point] : model.points3d) {
    data.points.push_back(point.xyz.cast<float>());
    data.colors.push_back(point.rgb);
  }
  return data;
}

std::vector<std::size_t> training_frames(const Dataset& data, int holdout_every) {
  std::vector<std::size_t> ids;
  for (std::size_t i = 0; i < data.frames.size(); ++i) {
    if (!is_held_out(i, holdout_every)) ids.push_back(i);
  }
  return ids;
}

std::vector<std::size_t> evaluation_frames(const Dataset& data, int holdout_every) {
  std::vector<std::size_t> ids;
  for (std::size_t i = 0; i < data.frames.size(); ++i) {
    if (holdout_every <= 0 || is_held_out(i, holdout_every)) ids.push_back(i);
  }
  return ids;
}

std::vector<float> to_float_rgb(const cv::Mat& rgb) {
  std::vector<float> out(static_cast<std::size_t>(rgb.rows) * rgb.cols * 3);
  for (int y = 0; y < rgb.rows; ++y) {
    const std::uint8_t* row = rgb.ptr<std::uint8_t>(y);
    for (int i = 0; i < rgb.cols * 3; ++i) out[static_cast<std::size_t>(y) * rgb.cols * 3 + i] = row[i] / 255.f;
  }
  return out;
}

}  // namespace hs::splat
