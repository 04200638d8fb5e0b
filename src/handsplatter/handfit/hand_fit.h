// One articulated hand (hand_model.h) fitted to every view's MediaPipe landmarks at once, with a
// 95% interval for every joint angle.
//
// Inputs: the registered views (undistorted cameras and poses), each landmark's detections
// (reconstruct/triangulate.h's observations: view, pixel, confidence), the subject's hand, and a
// start: the 21 points triangulated independently (any may be missing; the palm's six may not).
// Terms, each a residual block Ceres minimises together:
// - every detection against the model's landmark projected into its view, in pixels, weighted
//   by the square root of the view's presence score, with a Cauchy loss scaled to the residuals'
//   robust spread (median, re-estimated once at the first solution), so a view that swaps two
//   fingers or misplaces a curled one cannot pull the hand;
// - optionally (`use_masks`), every view's mask outline: each outline point against the nearest
//   projected finger capsule's edge, points nearer the palm or forearm left out;
// - optionally (`use_cloud`), the splat reconstruction: each hand-cloud point against the
//   nearest finger capsule's surface, points nearer the palm or forearm left out;
// - weak priors from published anatomy (hand_fit.cc cites them): phalanx length ratios, soft
//   joint limits, a pronated thumb, landmark offsets near zero.
// The landmark offsets (MediaPipe's points sit along the bones, off the joint centres) are
// estimated per subject, or held at zero when `estimate_offsets` is off.
//
// Intervals: two independent parts, angle ± 1.96 SD of their sum. The views' scatter: the
// parameters' covariance from the fit (Ceres, at the solution, the landmark residuals scaled by
// their own robust spread, and the priors), propagated to each angle through the anatomical (and
// the paper's) definition by central differences. The error every view shares
// (`shared_error`, shared_error.h): a systematic offset per landmark, propagated through the
// angle's gradient with respect to the joint centres; no residual shows it, and it is most of
// the error on curled fingers. The
// outline and cloud terms move the solution but add no certainty to it: their hundreds of
// points share the segmentation's and the carving's errors, so counting them would shrink the
// intervals far below the angles' real uncertainty. So do the detections of recovered views
// (LandmarkObservation::detected false): the landmark model's output on crops taken from the
// other views' results, whose errors follow those views'. Never a confident wrong answer: a palm
// fitted into a line is a failure (its normal, and every finger's hinge, undefined); an angle
// that moves along a direction nothing constrains is "not determined", a zero or non-finite
// interval a covariance failure, a joint bent more than 3 limit SDs past its range a failure,
// each with its reason in AngleInterval::why. An interval wider than `max_interval_deg` is a
// reading all the same (Verdict::kWide): its value and interval are reported, not dropped.
//
// Deterministic (one thread, no randomness). Pure function: safe to call from several threads.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "handsplatter/core/describe.h"
#include "handsplatter/goniometry/angles.h"
#include "handsplatter/handfit/hand_model.h"
#include "handsplatter/reconstruct/triangulate.h"

namespace hs::handfit {

struct HandFitOptions {
  // Cauchy scale of a landmark's reprojection residual, in multiples of the residuals' own
  // spread (estimated robustly from the data, so it holds at any image size and detector noise).
  double loss_scale_sigmas = 3;
  bool estimate_offsets = false;   // MediaPipe's along-bone offsets per subject (else zero)
  double offset_sigma = 0.15;      // prior SD of an offset, in lengths of the bone it lies on
  double length_ratio_sigma = 0.15;  // prior SD of log(phalanx length ratio)
  double limit_sigma_deg = 5;      // how softly a joint's range of motion bounds it
  int max_iterations = 200;
  // The silhouette term: each view's mask outline against the model's projected capsules, so
  // a finger that the landmarks bend wrongly must still match the outline it leaves.
  bool use_masks = false;
  double mask_sigma_px = 3;           // SD of the outline's position (the segmentation's)
  double outline_step_px = 4;         // spacing of the outline points
  // Neighbouring outline points share the segmentation's errors: a view's outline counts as at
  // most this many independent points.
  int outline_points_per_view = 40;
  // The cloud term: the carved splat means (the hand's surface in 3-D) against the capsules.
  bool use_cloud = false;
  double cloud_sigma = 0.02;          // SD of a point's distance to the surface, palm lengths
  int cloud_points_per_finger = 60;   // a finger's points count as at most this many
  int rounds = 3;                     // outline and cloud points re-assigned between solves
  // Carry the landmark error every view shares in the intervals (shared_error.h); off, they
  // hold the views' scatter alone (the intervals before issue 36, for comparison).
  bool shared_error = true;
  // An interval wider than this (high - low) makes the reading `wide`: 15 deg is +-7.5, what a
  // second examiner's goniometer adds (Ellis & Bruton 2002).
  double max_interval_deg = 15;
  // hs::Error naming the option for a value that is not positive (NaN included).
  void check() const;
};
HS_DESCRIBE(HandFitOptions, loss_scale_sigmas, estimate_offsets, offset_sigma, length_ratio_sigma,
            limit_sigma_deg, max_iterations, use_masks, mask_sigma_px, outline_step_px,
            outline_points_per_view, use_cloud, cloud_sigma, cloud_points_per_finger, rounds,
            shared_error, max_interval_deg)

// A reading's verdict: ok (its interval within max_interval_deg), wide (a value and its interval,
// not precise enough for a clinical decision), failed (no value: too few views, the fit failed,
// a joint bent past what it can do, ...; the reason beside it).
enum class Verdict { kOk, kWide, kFailed };
std::string_view verdict_name(Verdict verdict);  // "ok", "wide", "failed"

struct AngleInterval {
  JointId joint;
  AngleDefinition definition = AngleDefinition::kAnatomical;
  double angle_deg = 0;
  double low_deg = 0, high_deg = 0;  // 95%
  double sd_views_deg = 0;           // the views' scatter
  double sd_shared_deg = 0;          // the landmark error all views share (0 without shared_error)
  Verdict verdict = Verdict::kOk;
  // Why it is wide (its width) or failed (not determined by the views, a failed covariance, a
  // joint bent past its range); empty when ok.
  std::string why;
};

struct HandFitResult {
  bool fitted = false;
  std::string failure;            // why not, when not fitted
  HandParameters parameters;
  HandLandmarks3 joints{};        // joint centres (MediaPipe's order)
  HandLandmarks3 landmarks{};     // where the model puts MediaPipe's landmarks
  std::vector<AngleInterval> intervals;  // every measured joint under both definitions
  double landmark_sigma_px = 0;   // robust spread of the landmark residuals at the solution
  int observations = 0;           // landmark detections used
  int outliers = 0;               // of them, farther than the loss scale from the model
  std::array<double, 21> median_error_px{};  // per landmark, over its detections
  int iterations = 0;
  int outline_points = 0;         // outline points the silhouette term used (last round)
  int cloud_points = 0;           // cloud points the surface term used (last round)

  // The interval of `joint` under `definition`, if the fit produced one.
  std::optional<AngleInterval> interval(JointId joint, AngleDefinition definition) const;
};

// `masks`: one per view (an empty one: no mask there) or none at all; used with `use_masks`.
// `cloud`: the hand's surface points (world units, any density); used with `use_cloud`.
HandFitResult fit_hand(const std::vector<PosedCamera>& views,
                       const std::array<std::vector<LandmarkObservation>, 21>& observations,
                       const std::vector<cv::Mat>& masks,
                       const std::vector<Eigen::Vector3f>& cloud,
                       const std::array<std::optional<Eigen::Vector3d>, 21>& start,
                       Handedness hand, const HandFitOptions& options);

}  // namespace hs::handfit
