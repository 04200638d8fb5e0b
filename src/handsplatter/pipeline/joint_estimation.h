// The 21 hand points in 3-D from the views' landmarks, by each triangulation method, with and
// without hill climbing, and the quality checks that decide whether a point can be trusted.
//
// Pure computation: no files, no models. `measure` feeds it the registered views, their
// landmarks and masks and the carved hand cloud; tests feed it constructed scenes.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "handsplatter/core/describe.h"
#include "handsplatter/handfit/hand_fit.h"
#include "handsplatter/reconstruct/finger_fit.h"
#include "handsplatter/reconstruct/hill_climb.h"
#include "handsplatter/reconstruct/triangulate.h"

namespace hs {

enum class Triangulation { kPaper, kRobust };
// kHillClimb: the paper's, across the finger; kFingerFit: each finger's chain refitted to the
// cloud's surface (reconstruct/finger_fit.h), which also moves joints along the finger;
// kHandFit: one articulated hand fitted to every view's landmarks (handfit/hand_fit.h), started
// from the triangulation, with an interval per angle.
enum class Refinement { kNone, kHillClimb, kFingerFit, kHandFit };
std::string_view triangulation_name(Triangulation method);  // "paper", "robust"
std::string_view refinement_name(Refinement refinement);  // "none", "hillclimb", "fingerfit", "handfit"
const std::vector<Refinement>& all_refinements();
std::optional<Triangulation> triangulation_from_name(std::string_view name);
std::optional<Refinement> refinement_from_name(std::string_view name);
HS_DESCRIBE_ENUM(Triangulation, triangulation_name, triangulation_from_name)
HS_DESCRIBE_ENUM(Refinement, refinement_name, refinement_from_name)
// A joint-estimation method as the bench tools name it: "triangulation+refinement" (robust+none).
struct EstimationMethod {
  Triangulation triangulation = Triangulation::kRobust;
  Refinement refinement = Refinement::kNone;
};
std::optional<EstimationMethod> estimation_method_from_name(std::string_view name);

// One view's landmarks (pixels in its camera), the landmark model's presence score, and whether
// the palm detector found the hand there (false: recovered from a neighbour's crop or by
// projecting the hand, the landmark model's output on a crop the pipeline chose).
struct ViewObservation {
  int view = 0;
  std::array<Eigen::Vector2d, 21> pixels;
  double presence = 1;
  bool detected = true;
};

struct JointQcOptions {
  double max_reprojection_px = 12;  // mean over the views used (at the working image size)
  double min_mask_agreement = 0.5;  // share of the views used in which the point is in the mask
  int min_views = 3;
  // Share of the views that found the hand which must agree on the point (be its inliers). A
  // curled or hidden finger gets landmarks that disagree from view to view, and a handful that
  // happen to agree give a confident wrong point (BENCHMARKS.md, accuracy: QC).
  double min_view_share = 0.25;
  // Views in which the palm detector itself found the hand. Recovered views are the landmark
  // model's output on crops chosen from the found ones and repeat their errors, so a hand found
  // in fewer views than this is not measured at all, by any method (BENCHMARKS.md, issue 33).
  int min_detected_views = 4;
  void check() const;
};
HS_DESCRIBE(JointQcOptions, max_reprojection_px, min_mask_agreement, min_views, min_view_share,
            min_detected_views)

// Views that observe the hand, and of them those the palm detector found.
struct DetectedViews {
  int observed = 0, detected = 0;
};
DetectedViews detected_views(const std::array<std::vector<LandmarkObservation>, 21>& observations);
// Why a hand found by the palm detector in fewer than `least` of `views` registered views is
// not measured, in words; nullopt when it was found in enough.
std::optional<std::string> too_few_detections(const DetectedViews& found, int views, int least);

struct JointEstimationOptions {
  PaperTriangulationOptions paper;
  RobustTriangulationOptions robust;
  HillClimbOptions hill_climb;
  FingerFitOptions finger_fit;
  handfit::HandFitOptions handfit;
  JointQcOptions qc;
};
HS_DESCRIBE(JointEstimationOptions, paper, robust, hill_climb, finger_fit, handfit, qc)

// Whether a method reads the carved hand cloud: the paper's triangulation (its rays meet the
// cloud), hill climbing and the finger fit (they move toward it), the hand fit with its cloud
// term. The others need only the views, their landmarks and masks.
bool method_needs_cloud(Triangulation triangulation, Refinement refinement,
                        const JointEstimationOptions& options);

struct PointEstimate {
  TriangulatedPoint triangulated;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // after refinement (= triangulated if none)
  HillClimbResult hill_climb;                          // steps == 0 without refinement
  double mask_agreement = 0;
  bool excluded = true;
  std::string qc;  // why excluded, or "ok"
};

struct HandEstimate {
  Triangulation triangulation = Triangulation::kRobust;
  Refinement refinement = Refinement::kNone;
  std::array<PointEstimate, 21> points;
  std::optional<handfit::HandFitResult> fit;  // kHandFit only
  // Why no point of the hand is measured (too few detections, the hand fit failed); its every
  // point says it too.
  std::string failure;
};

// Observations regrouped per landmark, the form the triangulators take.
std::array<std::vector<LandmarkObservation>, 21> observations_by_landmark(
    const std::vector<ViewObservation>& views);

// masks[k] may be empty (no mask for that view): it then takes no part in the mask check.
// `field` is the hand cloud's density (needed for kHillClimb); kPaper and kFingerFit use the carved
// cloud's points. kFingerFit refits only when all 21 points triangulated. kHandFit's points are
// the fitted joint centres, checked as one model: all of them kept when the fit succeeded (its
// angles are judged by their intervals: angle_rows.h), all excluded with the reason when not.
// `hand` is the subject's (kHandFit needs to know which side is palmar).
HandEstimate estimate_hand(Triangulation triangulation, Refinement refinement,
                           const std::vector<PosedCamera>& views,
                           const std::array<std::vector<LandmarkObservation>, 21>& observations,
                           const std::vector<cv::Mat>& masks,
                           const std::vector<Eigen::Vector3f>& hand_points,
                           const DensityField* field, Handedness hand,
                           const JointEstimationOptions& options);

}  // namespace hs
