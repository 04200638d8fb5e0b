// `handsplatter inspect PATH`: what a COLMAP model folder, a PLY (splats, point cloud or mesh) or
// a nerfstudio transforms.json holds, as text or (--json) one JSON object on stdout.
//
// The kind is decided by the path: a folder with cameras.bin/.txt is a COLMAP model (a folder
// with only transforms.json is read as that); *.ply is a splat file when its vertex element has
// the 3DGS properties, else a mesh (with a face element) or a point cloud; *.json is a
// transforms file. With --truth, a COLMAP model's poses are compared with known ones
// (sfm/pose_error.h). Each file is read in full, so a malformed one fails here as it would in a run.
#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "commands.h"
#include "handsplatter/core/error.h"
#include "handsplatter/io/colmap_model.h"
#include "handsplatter/io/mesh_ply.h"
#include "handsplatter/io/splat_ply.h"
#include "handsplatter/io/transforms_json.h"
#include "handsplatter/sfm/pose_error.h"
#include "flags.h"

namespace hs::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct InspectArgs {
  fs::path path;
  fs::path truth;
  bool json = false;
};

std::string join_numbers(const std::vector<double>& values) {
  std::ostringstream out;
  out.precision(10);
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? " " : "") << values[i];
  return out.str();
}

json camera_json(const Camera& camera) {
  return {{"model", std::string(camera_model_name(camera.model))},
          {"width", camera.width},
          {"height", camera.height},
          {"params", camera.params}};
}

std::string camera_text(const Camera& camera) {
  return std::string(camera_model_name(camera.model)) + " " + std::to_string(camera.width) + "x" +
         std::to_string(camera.height) + " params " + join_numbers(camera.params);
}

template <typename Points>
json bounding_box(const Points& points) {
  if (points.empty()) return nullptr;
  Eigen::Vector3f lo = points.front();
  Eigen::Vector3f hi = lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};
}

std::string box_text(const json& box) {
  if (box.is_null()) return "empty";
  auto v = [](const json& a) {
    return join_numbers({a[0].get<double>(), a[1].get<double>(), a[2].get<double>()});
  };
  return "min (" + v(box["min"]) + ") max (" + v(box["max"]) + ")";
}

json pose_error_json(const ColmapModel& model, const fs::path& truth_folder, std::string& text) {
  const PoseErrorReport report = compare_poses(model, read_colmap_model(truth_folder));
  text += "poses against " + truth_folder.string() + " (after a similarity, scale " +
          join_numbers({report.scale}) + "):\n";
  json views = json::array();
  char line[256];
  for (const auto& v : report.views) {
    std::snprintf(line, sizeof line, "  %-24s centre %10.4f  rotation %8.4f deg\n", v.name.c_str(),
                  v.centre_error, v.rotation_deg);
    text += line;
    views.push_back({{"name", v.name}, {"centre_error", v.centre_error}, {"rotation_deg", v.rotation_deg}});
  }
  std::snprintf(line, sizeof line,
                "centre error median %.4f max %.4f; rotation error median %.4f max %.4f deg\n",
                report.median_centre_error, report.max_centre_error, report.median_rotation_deg,
                report.max_rotation_deg);
  text += line;
  std::string missing;
  for (const auto& name : report.missing) missing += " " + name;
  text += "not in the model: " + std::to_string(report.missing.size()) + " of " +
          std::to_string(report.missing.size() + report.views.size()) + missing + "\n";
  return {{"truth", truth_folder.string()},
          {"scale", report.scale},
          {"views", views},
          {"missing", report.missing},
          {"median_centre_error", report.median_centre_error},
          {"max_centre_error", report.max_centre_error},
          {"median_rotation_deg", report.median_rotation_deg},
          {"max_rotation_deg", report.max_rotation_deg}};
}

json inspect_colmap(const fs::path& folder, const fs::path& truth, std::string& text) {
  const ColmapModel model = read_colmap_model(folder);
  std::size_t track_total = 0;
  double error_total = 0;
  for (const auto& [id, point] : model.points3d) {
    track_total += point.track.size();
    error_total += point.error;
  }
  const double n_points = static_cast<double>(model.points3d.size());
  json cameras = json::array();
  text += "COLMAP model " + folder.string() + "\n";
  text += "cameras: " + std::to_string(model.cameras.size()) + "\n";
  for (const auto& [id, camera] : model.cameras) {
    json c = camera_json(camera);
    c["id"] = id;
    cameras.push_back(c);
    text += "  " + std::to_string(id) + ": " + camera_text(camera) + "\n";
  }
  const json mean_track = model.points3d.empty() ? json(nullptr) : json(track_total / n_points);
  const json mean_error = model.points3d.empty() ? json(nullptr) : json(error_total / n_points);
  text += "images: " + std::to_string(model.images.size()) + "\n";
  text += "points3D: " + std::to_string(model.points3d.size()) + "\n";
  if (!model.points3d.empty()) {
    text += "mean track length: " + join_numbers({mean_track.get<double>()}) + "\n";
    text += "mean reprojection error (px): " + join_numbers({mean_error.get<double>()}) + "\n";
  }
  json out = {{"kind", "colmap_model"},
              {"path", folder.string()},
              {"cameras", cameras},
              {"images", model.images.size()},
              {"points3d", model.points3d.size()},
              {"mean_track_length", mean_track},
              {"mean_reprojection_error", mean_error}};
  if (!truth.empty()) out["pose_error"] = pose_error_json(model, truth, text);
  return out;
}

bool is_splat_ply(const fs::path& path) {
  try {
    read_splat_ply_info(path);
    return true;
  } catch (const Error& e) {
    // Only "this is another kind of PLY" falls through; a malformed file is reported.
    if (e.what_part().starts_with("not a Gaussian splat PLY")) return false;
    throw;
  }
}

json inspect_ply(const fs::path& path, std::string& text) {
  if (is_splat_ply(path)) {
    const SplatPlyInfo info = read_splat_ply_info(path);
    const SplatCloud splats = read_splat_ply(path);
    std::vector<Eigen::Vector3f> means(splats.size());
    for (std::size_t i = 0; i < splats.size(); ++i) {
      means[i] = Eigen::Vector3f(splats.means[3 * i], splats.means[3 * i + 1], splats.means[3 * i + 2]);
    }
    const json box = bounding_box(means);
    text += "Gaussian splats " + path.string() + "\n";
    text += "splats: " + std::to_string(splats.size()) + "\n";
    text += "SH degree: " + std::to_string(splats.sh_degree) + "\n";
    text += "property order: " + info.property_order + "\n";
    text += "format: " + info.format + "\n";
    text += "bounding box: " + box_text(box) + "\n";
    return {{"kind", "splat_ply"},      {"path", path.string()},
            {"splats", splats.size()},  {"sh_degree", splats.sh_degree},
            {"property_order", info.property_order}, {"format", info.format},
            {"bounding_box", box}};
  }
  std::vector<Eigen::Vector3f> xyz;
  std::vector<std::array<std::uint8_t, 3>> rgb;
  read_point_ply(path, xyz, rgb);
  json out = {{"path", path.string()}, {"vertices", xyz.size()}, {"colour", !rgb.empty()},
              {"bounding_box", bounding_box(xyz)}};
  bool mesh = false;
  try {
    out["triangles"] = read_mesh_ply(path).faces.size();
    mesh = true;
  } catch (const Error& e) {
    // Without a face element it is a point cloud; a malformed face element is reported.
    if (!e.what_part().starts_with("PLY file has no 'face' element")) throw;
  }
  out["kind"] = mesh ? "mesh_ply" : "point_ply";
  text += std::string(mesh ? "triangle mesh " : "point cloud ") + path.string() + "\n";
  text += "vertices: " + std::to_string(xyz.size()) + (rgb.empty() ? "" : " (coloured)") + "\n";
  if (mesh) text += "triangles: " + out["triangles"].dump() + "\n";
  text += "bounding box: " + box_text(out["bounding_box"]) + "\n";
  return out;
}

json inspect_transforms(const fs::path& path, std::string& text) {
  const auto frames = read_transforms_json(path);
  // Frames usually share one camera; list each distinct one with how many frames use it.
  std::map<std::string, std::pair<json, int>> cameras;
  for (const auto& f : frames) {
    auto& entry = cameras[camera_text(f.camera)];
    entry.first = camera_json(f.camera);
    ++entry.second;
  }
  text += "nerfstudio transforms " + path.string() + "\n";
  text += "frames: " + std::to_string(frames.size()) + "\n";
  json list = json::array();
  for (const auto& [description, entry] : cameras) {
    text += "  camera " + description + " (" + std::to_string(entry.second) + " frames)\n";
    json c = entry.first;
    c["frames"] = entry.second;
    list.push_back(c);
  }
  return {{"kind", "transforms_json"}, {"path", path.string()}, {"frames", frames.size()},
          {"cameras", list}};
}

void run(const InspectArgs& args) {
  const fs::path& path = args.path;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error("no such file or folder", path.string());
  std::string text;
  json result;
  const std::string ext = path.extension().string();
  if (fs::is_directory(path)) {
    const bool has_model = fs::exists(path / "cameras.bin") || fs::exists(path / "cameras.txt");
    if (has_model) {
      result = inspect_colmap(path, args.truth, text);
    } else if (fs::exists(path / "transforms.json")) {
      result = inspect_transforms(path / "transforms.json", text);
    } else {
      // COLMAP's mapper writes its models into numbered subfolders.
      const bool numbered = fs::exists(path / "0" / "cameras.bin") || fs::exists(path / "0" / "cameras.txt");
      throw Error(std::string("folder holds neither a COLMAP model (cameras.bin/.txt) nor transforms.json") +
                      (numbered ? " (the model is in its subfolder 0)" : ""),
                  path.string());
    }
  } else if (ext == ".ply" || ext == ".PLY") {
    result = inspect_ply(path, text);
  } else if (ext == ".json") {
    result = inspect_transforms(path, text);
  } else {
    throw Error("cannot tell what this is (expected a COLMAP model folder, a .ply or a .json)",
                path.string());
  }
  if (!args.truth.empty() && result["kind"] != "colmap_model") {
    throw Error("poses can be compared only between COLMAP models", path.string());
  }
  if (args.json) {
    std::cout << result.dump() << "\n";
  } else {
    std::cout << text;
  }
}

}  // namespace

void register_inspect(CLI::App& app) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "inspect",
      "Summarise a COLMAP model folder, a splat / point / mesh .ply or a transforms.json");
  add_bound(*cmd, "PATH", args->path, "COLMAP model folder (e.g. sparse/0), .ply or .json file")
      ->required();
  add_bound(*cmd, "--truth", args->truth,
                  "A COLMAP model with the true poses of the same photos (e.g. a synthetic "
                  "capture's truth/): print each view's camera centre and rotation error after the "
                  "best similarity")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--json", args->json, "Print one JSON object instead of text");
  cmd->callback([args] { run(*args); });
}

}  // namespace hs::cli
