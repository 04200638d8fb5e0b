#include "handsplatter/pipeline/joint_inputs.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/hands/hands_json.h"
#include "handsplatter/io/splat_ply.h"
#include "handsplatter/report/measure_result.h"

namespace hs {

std::vector<ViewObservation> view_observations(const JointInputs& inputs) {
  std::vector<ViewObservation> observations;
  for (std::size_t v = 0; v < inputs.landmarks.size(); ++v) {
    if (!inputs.landmarks[v].found()) continue;
    observations.push_back({static_cast<int>(v),
                            inputs.landmarks[v].pixels(inputs.image_width[v], inputs.image_height[v]),
                            inputs.landmarks[v].hand.presence,
                            inputs.landmarks[v].source == LandmarkSource::kDetected});
  }
  return observations;
}

std::vector<ViewLandmarks> load_view_landmarks(const std::filesystem::path& dir,
                                               const std::vector<std::string>& names) {
  const auto entries = hands::read_landmarks_jsonl(dir / "landmarks.jsonl");
  std::ifstream in(dir / "sources.json");
  if (!in) throw Error("missing landmark sources", (dir / "sources.json").string());
  nlohmann::json sources;
  try {
    sources = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("malformed JSON (") + e.what() + ")", (dir / "sources.json").string());
  }
  std::vector<ViewLandmarks> out(names.size());
  for (const auto& entry : entries) {
    const auto at = std::find(names.begin(), names.end(), entry.image);
    if (at == names.end() || entry.hands.empty()) continue;
    ViewLandmarks& v = out[at - names.begin()];
    const auto& src = sources.value(entry.image, nlohmann::json::object());
    const std::string name = src.value("source", "detected");
    v.source = name == "recovered-neighbours"   ? LandmarkSource::kFromNeighbours
               : name == "recovered-projection" ? LandmarkSource::kFromProjection
                                                : LandmarkSource::kDetected;
    v.hand = entry.hands.front();
    v.hand.presence = src.value("presence", 1.0f);
  }
  return out;
}

JointInputs load_joint_inputs(const std::filesystem::path& workspace) {
  for (const char* stage : {"poses", "landmarks", "masks"}) {
    if (!std::filesystem::exists(workspace / stage / ".stage.json")) {
      throw Error(std::string("not a finished measure workspace (no ") + stage + " stage)",
                  workspace.string());
    }
  }
  JointInputs inputs;
  inputs.registered = load_registered_views(workspace / "poses");
  for (const auto& view : inputs.registered.views) {
    inputs.image_width.push_back(view.camera.width);
    inputs.image_height.push_back(view.camera.height);
  }
  inputs.landmarks = load_view_landmarks(workspace / "landmarks", inputs.registered.names);
  inputs.masks.assign(inputs.registered.names.size(), cv::Mat());
  for (std::size_t v = 0; v < inputs.registered.names.size(); ++v) {
    const auto path = workspace / "masks" / inputs.registered.names[v];
    if (std::filesystem::exists(path)) inputs.masks[v] = read_mask(path);
  }
  if (std::filesystem::exists(workspace / "cloud" / ".stage.json")) {
    std::vector<std::array<std::uint8_t, 3>> colours;
    read_point_ply(workspace / "cloud" / "hand_points.ply", inputs.hand_points, colours);
    inputs.has_cloud = true;
  }
  return inputs;
}

WorkspaceSubject load_workspace_subject(const std::filesystem::path& workspace) {
  WorkspaceSubject s;
  const auto file = workspace / "result.json";
  if (!std::filesystem::exists(file)) {
    throw Error("no result.json: measure the photos into this folder first", workspace.string());
  }
  const MeasureResult result = read_measure_result(file);
  s.name = result.subject;
  const auto hand = handedness_from_name(result.hand);
  if (!hand) throw Error("result.json names no hand (left or right)", file.string());
  s.hand = *hand;
  s.inputs = load_joint_inputs(workspace);
  return s;
}

std::unique_ptr<DensityField> cloud_density(const JointInputs& inputs) {
  if (!inputs.has_cloud) return nullptr;
  return std::make_unique<DensityField>(inputs.hand_points, hand_frame(inputs.hand_points));
}

HandEstimate estimate_from_inputs(const JointInputs& inputs, Triangulation triangulation,
                                  Refinement refinement, const DensityField* field,
                                  Handedness hand, const JointEstimationOptions& options) {
  if (!inputs.has_cloud && method_needs_cloud(triangulation, refinement, options)) {
    throw Error(std::string("the method ") + std::string(triangulation_name(triangulation)) + "+" +
                    std::string(refinement_name(refinement)) +
                    " reads the hand cloud, and this measurement made none (train the splats)",
                "joint estimation");
  }
  return estimate_hand(triangulation, refinement, inputs.registered.views,
                       observations_by_landmark(view_observations(inputs)), inputs.masks,
                       inputs.hand_points, field, hand, options);
}

}  // namespace hs
