#include "handsplatter/io/synthetic_colmap.h"

#include <algorithm>
#include <random>

#include "handsplatter/core/error.h"

namespace hs {

ColmapModel make_synthetic_colmap_model(const SyntheticColmapOptions& options) {
  if (!(options.num_cameras > 0 && options.num_images >= 2 && options.max_track_length >= 2 &&
        options.num_points >= 0 && options.unmatched_per_image >= 0)) {
    throw UsageError("synthetic COLMAP model needs >= 1 camera, >= 2 images, tracks of >= 2",
                     "SyntheticColmapOptions");
  }
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> pixel(0.0, 640.0);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  ColmapModel model;

  constexpr CameraModel kModels[] = {CameraModel::kPinhole, CameraModel::kSimpleRadial,
                                     CameraModel::kOpenCV, CameraModel::kSimplePinhole,
                                     CameraModel::kRadial};
  for (int c = 0; c < options.num_cameras; ++c) {
    Camera camera;
    camera.model = kModels[c % std::size(kModels)];
    camera.width = 640 + 2 * c;
    camera.height = 480 + c;
    camera.params.resize(static_cast<std::size_t>(camera_model_num_params(camera.model)));
    for (double& p : camera.params) p = 0.01 * unit(rng);
    camera.params[0] = 500 + 100 * (unit(rng) + 1);  // focal length(s) first in every model
    if (camera.model == CameraModel::kPinhole || camera.model == CameraModel::kOpenCV) {
      camera.params[1] = camera.params[0] * 1.01;
      camera.params[2] = 320.5;
      camera.params[3] = 240.25;
    } else {
      camera.params[1] = 320.5;
      camera.params[2] = 240.25;
    }
    model.cameras[static_cast<std::uint32_t>(c + 1)] = camera;
  }

  for (int i = 0; i < options.num_images; ++i) {
    ColmapImage image;
    image.camera_id = static_cast<std::uint32_t>(i % options.num_cameras + 1);
    image.name = "view_" + std::to_string(1000 + i) + ".jpg";
    const Eigen::Quaterniond q{gaussian(rng), gaussian(rng), gaussian(rng), gaussian(rng)};
    image.cam_from_world = Rigid3(q.normalized(), Eigen::Vector3d{unit(rng), unit(rng), 4 + unit(rng)});
    model.images[static_cast<std::uint32_t>(2 * i + 1)] = image;  // ids need not be dense
  }

  std::vector<std::uint32_t> image_ids;
  for (const auto& [id, image] : model.images) image_ids.push_back(id);
  const int max_track = std::min(options.max_track_length, options.num_images);
  std::uniform_int_distribution<int> track_length(2, max_track);
  for (int p = 0; p < options.num_points; ++p) {
    const std::uint64_t point_id = 10 + 3 * static_cast<std::uint64_t>(p);
    ColmapPoint3D point;
    point.xyz = Eigen::Vector3d{unit(rng), unit(rng), unit(rng)};
    for (auto& c : point.rgb) c = static_cast<std::uint8_t>(rng() & 0xff);
    point.error = 0.5 * (unit(rng) + 1);
    std::shuffle(image_ids.begin(), image_ids.end(), rng);
    const int n = track_length(rng);
    for (int k = 0; k < n; ++k) {
      ColmapImage& image = model.images[image_ids[static_cast<std::size_t>(k)]];
      point.track.push_back({image_ids[static_cast<std::size_t>(k)],
                             static_cast<std::uint32_t>(image.points2d.size())});
      image.points2d.push_back({Eigen::Vector2d{pixel(rng), pixel(rng)}, point_id});
    }
    model.points3d[point_id] = std::move(point);
  }
  for (auto& [id, image] : model.images) {
    for (int k = 0; k < options.unmatched_per_image; ++k) {
      image.points2d.push_back({Eigen::Vector2d{pixel(rng), pixel(rng)}, kInvalidPoint3DId});
    }
  }
  return model;
}

}  // namespace hs
