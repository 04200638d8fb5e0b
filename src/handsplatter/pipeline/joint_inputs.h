// What the joint and angle step reads from a finished `measure` workspace: the registered
// views, each view's landmarks, the masks and the carved hand cloud. `measure` computes its
// results from it, and `sweep` re-runs only this step over a grid of parameters.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "handsplatter/goniometry/angles.h"
#include "handsplatter/pipeline/angle_rows.h"
#include "handsplatter/pipeline/joint_estimation.h"
#include "handsplatter/pipeline/registered_views.h"
#include "handsplatter/pipeline/view_landmarks.h"

namespace hs {

struct JointInputs {
  RegisteredViews registered;
  std::vector<ViewLandmarks> landmarks;    // one per registered view
  std::vector<cv::Mat> masks;              // one per registered view (empty: none)
  bool has_cloud = false;                  // the workspace carved a hand cloud
  std::vector<Eigen::Vector3f> hand_points;  // the cloud's points (empty without one)
  std::vector<int> image_width, image_height;  // of each registered view
};

// A finished workspace's subject and hand, as its result.json names them, and its joint inputs:
// what re-running only the joints and angles needs (`sweep`, bench/rescore). hs::Error naming
// the workspace when result.json is missing or malformed.
struct WorkspaceSubject {
  std::string name;
  Handedness hand = Handedness::kRight;
  JointInputs inputs;
};
WorkspaceSubject load_workspace_subject(const std::filesystem::path& workspace);

// The views' landmarks as triangulation input (views without a hand left out).
std::vector<ViewObservation> view_observations(const JointInputs& inputs);

// Stage folders of a workspace (poses/, landmarks/, masks/ and cloud/ when it was made);
// hs::Error naming the workspace when one of the first three is missing.
JointInputs load_joint_inputs(const std::filesystem::path& workspace);
// The landmarks stage's files: landmarks.jsonl (MediaPipe's schema) and sources.json.
std::vector<ViewLandmarks> load_view_landmarks(const std::filesystem::path& dir,
                                               const std::vector<std::string>& names);

// The cloud's density field for hill climbing (its frame is the hand's); null without a cloud.
std::unique_ptr<DensityField> cloud_density(const JointInputs& inputs);

// The hand points of one method. `field` is the cloud's density (may be null without a cloud);
// hs::Error when the method needs the cloud and the inputs have none.
HandEstimate estimate_from_inputs(const JointInputs& inputs, Triangulation triangulation,
                                  Refinement refinement, const DensityField* field,
                                  Handedness hand, const JointEstimationOptions& options);

}  // namespace hs
