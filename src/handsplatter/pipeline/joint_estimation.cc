#include "handsplatter/pipeline/joint_estimation.h"

#include <cmath>
#include <set>
#include <sstream>

#include "handsplatter/core/error.h"

namespace hs {

std::string_view triangulation_name(Triangulation method) {
  return method == Triangulation::kPaper ? "paper" : "robust";
}

std::string_view refinement_name(Refinement refinement) {
  switch (refinement) {
    case Refinement::kNone: return "none";
    case Refinement::kHillClimb: return "hillclimb";
    case Refinement::kFingerFit: return "fingerfit";
    case Refinement::kHandFit: return "handfit";
  }
  return "none";
}

const std::vector<Refinement>& all_refinements() {
  static const std::vector<Refinement> all = {Refinement::kNone, Refinement::kHillClimb,
                                              Refinement::kFingerFit, Refinement::kHandFit};
  return all;
}

std::optional<Refinement> refinement_from_name(std::string_view name) {
  for (Refinement r : all_refinements()) {
    if (name == refinement_name(r)) return r;
  }
  return std::nullopt;
}

std::optional<Triangulation> triangulation_from_name(std::string_view name) {
  if (name == "paper") return Triangulation::kPaper;
  if (name == "robust") return Triangulation::kRobust;
  return std::nullopt;
}

std::optional<EstimationMethod> estimation_method_from_name(std::string_view name) {
  const auto plus = name.find('+');
  if (plus == std::string_view::npos) return std::nullopt;
  const auto t = triangulation_from_name(name.substr(0, plus));
  const auto r = refinement_from_name(name.substr(plus + 1));
  if (!t || !r) return std::nullopt;
  return EstimationMethod{*t, *r};
}

void JointQcOptions::check() const {
  if (!(max_reprojection_px > 0)) {
    throw OptionError("the reprojection limit must be positive", &max_reprojection_px, "JointQcOptions::max_reprojection_px");
  }
  if (!(min_mask_agreement >= 0 && min_mask_agreement <= 1)) {
    throw OptionError("the mask agreement must be in [0, 1]", &min_mask_agreement, "JointQcOptions::min_mask_agreement");
  }
  if (min_views < 2) throw OptionError("at least 2 views are needed", &min_views, "JointQcOptions::min_views");
  if (min_detected_views < 2) {
    throw OptionError("at least 2 detected views are needed", &min_detected_views, "JointQcOptions::min_detected_views");
  }
  if (!(min_view_share >= 0 && min_view_share <= 1)) {
    throw OptionError("the share of agreeing views must be in [0, 1]", &min_view_share, "JointQcOptions::min_view_share");
  }
}

std::array<std::vector<LandmarkObservation>, 21> observations_by_landmark(
    const std::vector<ViewObservation>& views) {
  std::array<std::vector<LandmarkObservation>, 21> out;
  for (const auto& v : views) {
    for (int l = 0; l < 21; ++l) out[l].push_back({v.view, v.pixels[l], v.presence, v.detected});
  }
  return out;
}

DetectedViews detected_views(const std::array<std::vector<LandmarkObservation>, 21>& observations) {
  DetectedViews out;
  std::set<int> observed, detected;
  for (const auto& per_landmark : observations) {
    for (const auto& o : per_landmark) {
      observed.insert(o.view);
      if (o.detected) detected.insert(o.view);
    }
  }
  out.observed = static_cast<int>(observed.size());
  out.detected = static_cast<int>(detected.size());
  return out;
}

std::optional<std::string> too_few_detections(const DetectedViews& found, int views, int least) {
  if (found.detected >= least) return std::nullopt;
  const int recovered = found.observed - found.detected;
  return "the palm detector found the hand in only " + std::to_string(found.detected) + " of the " +
         std::to_string(views) + " views (" + std::to_string(least) + " needed" +
         (recovered > 0 ? "; the " + std::to_string(recovered) + " views recovered from them repeat their errors" : "") +
         "): photograph the hand again";
}

namespace {

std::string format_px(double value) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << value;
  return s.str();
}

double mask_agreement(const Eigen::Vector3d& point, const std::vector<int>& views_used,
                      const std::vector<PosedCamera>& views, const std::vector<cv::Mat>& masks) {
  int checked = 0, inside = 0;
  for (int v : views_used) {
    if (masks[v].empty()) continue;
    ++checked;
    const auto pixel = project_into_image(views[v], point);
    if (pixel && masks[v].at<unsigned char>(static_cast<int>(pixel->y()),
                                            static_cast<int>(pixel->x())) != 0) {
      ++inside;
    }
  }
  return checked == 0 ? 1.0 : static_cast<double>(inside) / checked;
}

}  // namespace

bool method_needs_cloud(Triangulation triangulation, Refinement refinement,
                        const JointEstimationOptions& options) {
  return triangulation == Triangulation::kPaper || refinement == Refinement::kHillClimb ||
         refinement == Refinement::kFingerFit ||
         (refinement == Refinement::kHandFit && options.handfit.use_cloud);
}

HandEstimate estimate_hand(Triangulation triangulation, Refinement refinement,
                           const std::vector<PosedCamera>& views,
                           const std::array<std::vector<LandmarkObservation>, 21>& observations,
                           const std::vector<cv::Mat>& masks,
                           const std::vector<Eigen::Vector3f>& hand_points,
                           const DensityField* field, Handedness hand,
                           const JointEstimationOptions& options) {
  options.qc.check();
  if (masks.size() != views.size()) throw Error("one mask slot per view is needed", "joint estimation");
  if (refinement == Refinement::kHillClimb && field == nullptr) {
    throw Error("hill climbing needs the hand cloud", "joint estimation");
  }
  HandEstimate estimate;
  estimate.triangulation = triangulation;
  estimate.refinement = refinement;
  if (const auto why = too_few_detections(detected_views(observations), static_cast<int>(views.size()),
                                           options.qc.min_detected_views)) {
    for (auto& p : estimate.points) p.qc = *why;
    estimate.failure = *why;
    return estimate;
  }
  bool all_valid = true;
  for (int l = 0; l < 21; ++l) {
    PointEstimate& p = estimate.points[l];
    p.triangulated = triangulation == Triangulation::kPaper
                         ? triangulate_paper(hand_points, views, observations[l], options.paper)
                         : triangulate_robust(views, observations[l], options.robust);
    all_valid = all_valid && p.triangulated.valid;
    if (!p.triangulated.valid) {
      p.qc = p.triangulated.failure;
      continue;
    }
    p.position = p.triangulated.position;
    if (refinement == Refinement::kHillClimb) {
      p.hill_climb = hill_climb(*field, p.position, options.hill_climb);
      p.position = p.hill_climb.position;
    }
  }
  if (refinement == Refinement::kFingerFit && all_valid) {
    std::array<Eigen::Vector3d, 21> landmarks;
    for (int l = 0; l < 21; ++l) landmarks[l] = estimate.points[l].position;
    const auto fitted = fit_finger_chains(hand_points, landmarks, options.finger_fit);
    for (int l = 0; l < 21; ++l) estimate.points[l].position = fitted[l];
  }
  if (refinement == Refinement::kHandFit) {
    std::array<std::optional<Eigen::Vector3d>, 21> start;
    for (int l = 0; l < 21; ++l) {
      if (estimate.points[l].triangulated.valid) start[l] = estimate.points[l].position;
    }
    estimate.fit = handfit::fit_hand(views, observations, masks, hand_points, start, hand, options.handfit);
    if (!estimate.fit->fitted) estimate.failure = "hand fit failed: " + estimate.fit->failure;
    for (int l = 0; l < 21; ++l) {
      PointEstimate& p = estimate.points[l];
      if (!estimate.fit->fitted) {
        p.excluded = true;
        p.qc = estimate.failure;
        continue;
      }
      p.position = estimate.fit->joints[l];
      // The model places every point, from every view that detected the hand.
      p.triangulated.valid = true;
      p.triangulated.views_used.clear();
      for (const auto& o : observations[l]) p.triangulated.views_used.push_back(o.view);
      p.mask_agreement = mask_agreement(p.position, p.triangulated.views_used, views, masks);
      p.excluded = false;
      p.qc = "ok";
    }
    return estimate;
  }
  for (int l = 0; l < 21; ++l) {
    PointEstimate& p = estimate.points[l];
    if (!p.triangulated.valid) continue;
    p.mask_agreement = mask_agreement(p.position, p.triangulated.views_used, views, masks);
    const int used = static_cast<int>(p.triangulated.views_used.size());
    const int observed = static_cast<int>(observations[l].size());
    if (used < options.qc.min_views) {
      p.qc = "supported by " + std::to_string(used) + " views (" +
             std::to_string(options.qc.min_views) + " needed: poor coverage)";
    } else if (used < options.qc.min_view_share * observed) {
      p.qc = "only " + std::to_string(used) + " of the " + std::to_string(observed) +
             " views that found the hand agree on it (" +
             std::to_string(static_cast<int>(std::lround(100 * options.qc.min_view_share))) +
             "% needed: occluded or ambiguous)";
    } else if (p.triangulated.mean_reprojection_px > options.qc.max_reprojection_px) {
      p.qc = "reprojection error " + format_px(p.triangulated.mean_reprojection_px) +
             " px exceeds " + format_px(options.qc.max_reprojection_px) + " px (occluded?)";
    } else if (p.mask_agreement < options.qc.min_mask_agreement) {
      p.qc = "outside the hand mask in " +
             std::to_string(static_cast<int>(std::lround(100 * (1 - p.mask_agreement)))) +
             "% of its views (segmentation failure?)";
    } else {
      p.excluded = false;
      p.qc = "ok";
    }
  }
  return estimate;
}

}  // namespace hs
