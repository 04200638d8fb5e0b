// `handsplatter splat train|render|eval`: Gaussian splats of a capture on the CPU (splat/).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/core/log.h"
#include "handsplatter/core/progress.h"
#include "handsplatter/io/colmap_model.h"
#include "handsplatter/io/mesh_ply.h"
#include "handsplatter/io/splat_ply.h"
#include "handsplatter/splat/geometry.h"
#include "handsplatter/splat/metrics.h"
#include "handsplatter/splat/rasterize.h"
#include "handsplatter/splat/trainer.h"
#include "flags.h"

namespace hs::cli {
namespace {

struct SplatArgs {
  std::filesystem::path images, colmap, masks, out, ply, mesh;
  int max_size = 640;
  splat::TrainOptions train;
  std::string background = "0,0,0";
};

Eigen::Vector3f parse_background(const std::string& text) {
  float r = 0, g = 0, b = 0;
  char extra = 0;
  if (std::sscanf(text.c_str(), "%f,%f,%f%c", &r, &g, &b, &extra) != 3 || !(r >= 0 && r <= 1) ||
      !(g >= 0 && g <= 1) || !(b >= 0 && b <= 1)) {
    throw UsageError("--background must be R,G,B in [0, 1], not '" + text + "'", "--background");
  }
  return {r, g, b};
}

splat::DatasetPaths dataset_paths(const SplatArgs& a) {
  splat::DatasetPaths paths{a.images, a.colmap, std::nullopt};
  if (!a.masks.empty()) paths.masks = a.masks;
  return paths;
}

std::string format_scores(const splat::EvalResult& r, std::size_t views) {
  char line[200];
  std::snprintf(line, sizeof line, "PSNR %.2f dB  SSIM %.4f  hand-pixel PSNR %.2f dB  (%zu held-out views)",
                r.mean_psnr, r.mean_ssim, r.mean_hand_psnr, views);
  return line;
}

void run_train(const SplatArgs& a) {
  const splat::Dataset data = splat::load_dataset(dataset_paths(a), a.max_size);
  Progress progress("splat train", static_cast<std::uint64_t>(a.train.iterations));
  splat::TrainStats stats;
  const SplatCloud splats = splat::train(data, a.train, &stats, [&](int step, double loss, std::size_t n, double rate) {
    char detail[96];
    std::snprintf(detail, sizeof detail, "loss %.4f  splats %.1fk  %.1f it/s", loss, n / 1000.0, rate);
    progress.update(static_cast<std::uint64_t>(step), detail);
  });
  progress.finish();
  write_splat_ply(splats, a.out);
  char line[200];
  std::snprintf(line, sizeof line, "%zu splats in %.1f s (%d iterations, %.1f it/s at the end), written to %s",
                stats.splats, stats.seconds, stats.iterations, stats.last_iterations_per_second, a.out.c_str());
  log_info(line);
  const auto held_out = a.train.holdout_every > 0 ? splat::evaluation_frames(data, a.train.holdout_every)
                                                  : std::vector<std::size_t>{};
  if (!held_out.empty()) {
    log_info(format_scores(splat::evaluate(splats, data, held_out, Eigen::Vector3f::Zero()), held_out.size()));
  }
}

void run_render(const SplatArgs& a) {
  const SplatCloud splats = read_splat_ply(a.ply);
  const ColmapModel model = read_colmap_model(a.colmap);
  std::filesystem::create_directories(a.out);
  splat::RenderSettings settings;
  settings.background = parse_background(a.background);
  splat::RenderOutput out;
  splat::RasterState state;
  Progress progress("splat render", model.images.size());
  std::uint64_t done = 0;
  for (const auto& [id, image] : model.images) {
    const auto camera = model.cameras.find(image.camera_id);
    const std::string where = a.colmap.string() + " image " + image.name;
    if (camera == model.cameras.end()) throw Error("image refers to a missing camera", where);
    splat::View view = splat::make_view(camera->second, image.cam_from_world, where);
    const double scale = std::min(1.0, static_cast<double>(a.max_size) / std::max(view.width, view.height));
    view = view.resized(std::max(1, static_cast<int>(std::lround(view.width * scale))),
                        std::max(1, static_cast<int>(std::lround(view.height * scale))));
    splat::render(splats, view, settings, out, state);
    cv::Mat rgb(view.height, view.width, CV_8UC3);
    for (std::size_t i = 0; i < out.rgb.size(); ++i) {
      rgb.data[i] = static_cast<std::uint8_t>(std::lround(std::clamp(out.rgb[i], 0.f, 1.f) * 255.f));
    }
    std::filesystem::path name = std::filesystem::path(image.name).filename();
    name.replace_extension(".png");
    write_image(a.out / name, rgb);
    progress.update(++done);
  }
  progress.finish();
  log_info("rendered " + std::to_string(done) + " views into " + a.out.string());
}

void run_eval(const SplatArgs& a) {
  const SplatCloud splats = read_splat_ply(a.ply);
  const splat::Dataset data = splat::load_dataset(dataset_paths(a), a.max_size);
  const auto frames = splat::evaluation_frames(data, a.train.holdout_every);
  const splat::EvalResult r = splat::evaluate(splats, data, frames, parse_background(a.background));
  for (const auto& v : r.views) {
    std::printf("%s\tPSNR %.2f\tSSIM %.4f\thand PSNR %.2f\n", v.name.c_str(), v.psnr, v.ssim, v.hand_psnr);
  }
  std::printf("mean\tPSNR %.2f\tSSIM %.4f\thand PSNR %.2f\t(%zu views)\n", r.mean_psnr, r.mean_ssim,
              r.mean_hand_psnr, frames.size());
  if (a.mesh.empty()) return;
  if (a.masks.empty()) throw UsageError("--mesh needs --masks (splats are kept when inside every mask)", "--mesh");
  // The acceptance's definition: opaque splats (> 0.5) inside the true masks; within 2 units.
  const auto points = splat::hand_points(splats, data, 0.5f);
  const splat::SurfaceAgreement g = splat::surface_agreement(points, read_mesh_ply(a.mesh), 2.0, 1);
  std::printf("surface\t%zu hand splats\tmedian %.3f\tmean %.3f\tp90 %.3f\tcoverage(2) %.3f\n", g.points,
              g.median, g.mean, g.p90, g.coverage);
}

void add_max_size(CLI::App* cmd, SplatArgs& a) {
  add_bound(*cmd, "--max-size", a.max_size, "Longest image side in pixels (images are scaled down to it)")
      ->capture_default_str();
}

void add_holdout(CLI::App* cmd, SplatArgs& a) {
  add_bound(*cmd, "--holdout", a.train.holdout_every,
                  "Hold out every Nth view (0, 8, 16, ...) for evaluation; 0 = none")
      ->capture_default_str();
}

}  // namespace

void register_splat(CLI::App& app) {
  auto args = std::make_shared<SplatArgs>();
  CLI::App* splat = app.add_subcommand("splat", "Gaussian splats on the CPU: train, render, evaluate");
  splat->require_subcommand(1);

  CLI::App* train = splat->add_subcommand("train", "Train splats on photos with known cameras");
  add_bound(*train, "--images", args->images, "Folder of photos named as in the COLMAP model")->required();
  add_bound(*train, "--colmap", args->colmap, "COLMAP model folder (PINHOLE / SIMPLE_PINHOLE cameras)")->required();
  add_bound(*train, "--out", args->out, "Output .ply (standard 3DGS layout)")->required();
  add_bound(*train, "--iterations", args->train.iterations, "Training steps")->capture_default_str();
  add_bound(*train, "--masks", args->masks, "Hand masks (same file names): train alpha to them");
  add_bound(*train, "--sh-degree", args->train.sh_degree, "Spherical harmonics degree 0-3")->capture_default_str();
  add_max_size(train, *args);
  add_bound(*train, "--seed", args->train.seed, "Random seed")->capture_default_str();
  add_holdout(train, *args);
  add_bound(*train, "--max-splats", args->train.densify.max_splats, "Splat budget")->capture_default_str();
  add_bound(*train, "--densify-grad", args->train.densify.grad_threshold,
                    "Clone/split splats whose mean image-space gradient (NDC) exceeds this")->capture_default_str();
  add_bound(*train, "--flatten", args->train.flatten_weight,
                    "Weight of the flattening term (keeps splat means on the surface)")->capture_default_str();
  train->callback([args] { run_train(*args); });

  CLI::App* render = splat->add_subcommand("render", "Render a splat .ply from every camera of a COLMAP model");
  add_bound(*render, "--ply", args->ply, "Splats (.ply from any 3DGS-compatible trainer)")->required();
  add_bound(*render, "--colmap", args->colmap, "COLMAP model folder")->required();
  add_bound(*render, "--out", args->out, "Output folder for the PNGs")->required();
  add_bound(*render, "--background", args->background, "Background R,G,B in [0, 1]")->capture_default_str();
  add_max_size(render, *args);
  render->callback([args] { run_render(*args); });

  CLI::App* eval = splat->add_subcommand("eval", "PSNR and SSIM of splats on held-out views");
  add_bound(*eval, "--ply", args->ply, "Splats .ply")->required();
  add_bound(*eval, "--colmap", args->colmap, "COLMAP model folder")->required();
  add_bound(*eval, "--images", args->images, "Folder of photos")->required();
  add_bound(*eval, "--masks", args->masks, "Score only the hand: photo and render composited onto the background");
  add_bound(*eval, "--background", args->background, "Background R,G,B in [0, 1]")->capture_default_str();
  add_bound(*eval, "--mesh", args->mesh,
                   "True surface .ply: also report the distance of opaque hand splats to it (needs --masks)");
  add_max_size(eval, *args);
  add_holdout(eval, *args);
  eval->callback([args] { run_eval(*args); });
}

}  // namespace hs::cli
