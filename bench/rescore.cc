// bench_rescore OUT WORKSPACE... [--methods T+R,...] [--no-offsets] [--loss-sigmas K]
//                                [--max-interval DEG] [--true-landmarks COHORT] [--drop-occluded COHORT]
//                                [--set PATH=VALUE]...
// (--set: any member of JointEstimationOptions by its path, e.g. robust.inlier_threshold_px=8)
// --true-landmarks: every view's landmarks replaced by the true joint centres projected there
// (COHORT/SUBJECT/truth/landmarks2d.json; a view with a point behind its camera gets none), with
// the workspace's own cameras: what the joint step would measure from a perfect landmark model.
// --drop-occluded COHORT: the workspace's own landmarks, less every finger landmark that the
// truth marks hidden in a view: what the fit would measure if it knew which detections are
// guesses at a hidden joint.
//
// Re-runs only the joints and angles of finished `measure` workspaces with this build's code,
// per method (triangulation+refinement, each under both angle definitions), without writing
// into the workspaces: what iterating on the joint step needs when re-measuring the cohort
// would take an hour. Writes OUT/<triangulation>+<refinement>+<definition>.csv (angles.csv's
// columns, every subject) and OUT/timing.csv (wall seconds per subject and method) and
// OUT/handfit.csv (per subject: the hand fit's residual spread, outliers, offsets, median width). Score them
// with `handsplatter agreement --reference COHORT/truth_angles.csv --measured OUT/M.csv`.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench_main.h"
#include "methods.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/numeric.h"
#include "handsplatter/core/settings.h"
#include "handsplatter/handfit/hand_model.h"
#include "handsplatter/pipeline/angle_rows.h"
#include "handsplatter/pipeline/joint_inputs.h"
#include "handsplatter/synth/capture.h"

namespace {

// COHORT/SUBJECT/truth/landmarks2d.json's views by image stem.
std::map<std::string, hs::TrueViewLandmarks> true_views(const std::filesystem::path& cohort,
                                                        const hs::WorkspaceSubject& s) {
  std::map<std::string, hs::TrueViewLandmarks> by_view;
  for (auto& v : hs::read_true_landmarks(cohort / s.name / "truth" / "landmarks2d.json")) {
    by_view[std::filesystem::path(v.image).stem().string()] = std::move(v);
  }
  return by_view;
}

// The truth of the workspace's view `v`: hs::Error naming the cohort's subject when it has none.
const hs::TrueViewLandmarks& true_view(const std::map<std::string, hs::TrueViewLandmarks>& by_view,
                                       const std::filesystem::path& cohort, const hs::WorkspaceSubject& s,
                                       std::size_t v) {
  const std::string name = std::filesystem::path(s.inputs.registered.names[v]).stem().string();
  const auto truth = by_view.find(name);
  if (truth == by_view.end()) throw hs::Error("no true landmarks for view " + name, (cohort / s.name).string());
  return truth->second;
}

// The workspace's views given the true joint centres as their landmarks (see the file comment).
void use_true_landmarks(const std::filesystem::path& cohort, hs::WorkspaceSubject& s) {
  const auto by_view = true_views(cohort, s);
  hs::JointInputs& in = s.inputs;
  for (std::size_t v = 0; v < in.landmarks.size(); ++v) {
    const auto& pixels = true_view(by_view, cohort, s, v).pixels;
    hs::ViewLandmarks& view = in.landmarks[v];
    view.source = hs::LandmarkSource::kNone;
    if (!std::all_of(pixels.begin(), pixels.end(), [](const auto& p) { return p.has_value(); })) continue;
    view.source = hs::LandmarkSource::kDetected;
    view.hand.presence = 1.f;
    for (int l = 0; l < hs::kNumLandmarks; ++l) {
      view.hand.landmarks[l].x() = static_cast<float>(pixels[l]->x() / in.image_width[v]);
      view.hand.landmarks[l].y() = static_cast<float>(pixels[l]->y() / in.image_height[v]);
    }
  }
}

// The workspace's own detections less those of a finger landmark that the truth marks hidden in
// that view (see the file comment). The palm's six stay: the fit starts from them, and the truth
// calls a knuckle hidden from every palmar view (palm skin lies over it).
std::array<std::vector<hs::LandmarkObservation>, 21> visible_observations(const std::filesystem::path& cohort,
                                                                          const hs::WorkspaceSubject& s) {
  const auto by_view = true_views(cohort, s);
  std::vector<const hs::TrueViewLandmarks*> truth;
  for (std::size_t v = 0; v < s.inputs.landmarks.size(); ++v) truth.push_back(&true_view(by_view, cohort, s, v));
  auto all = hs::observations_by_landmark(hs::view_observations(s.inputs));
  const auto& palm = hs::handfit::kPalmLandmarks;
  for (int l = 0; l < hs::kNumLandmarks; ++l) {
    if (std::find(palm.begin(), palm.end(), l) != palm.end()) continue;
    std::erase_if(all[l], [&](const hs::LandmarkObservation& o) { return truth[o.view]->occluded[l]; });
  }
  return all;
}

int run(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::vector<hs::EstimationMethod> methods = hs::bench::parse_methods("robust+none,robust+handfit");
  hs::JointEstimationOptions options;
  std::vector<std::filesystem::path> workspaces;
  std::vector<std::string> settings;  // --set PATH=VALUE on JointEstimationOptions, after the rest
  std::filesystem::path out, true_landmarks, drop_occluded;
  for (std::size_t i = 0; i < args.size(); ++i) {
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw hs::UsageError("needs a value", args[i]);
      return args[++i];
    };
    if (args[i] == "--methods") methods = hs::bench::parse_methods(value());
    else if (args[i] == "--no-offsets") options.handfit.estimate_offsets = false;
    else if (args[i] == "--offsets") options.handfit.estimate_offsets = true;
    else if (args[i] == "--masks") options.handfit.use_masks = true;
    else if (args[i] == "--cloud") options.handfit.use_cloud = true;
    else if (args[i] == "--cloud-points") options.handfit.cloud_points_per_finger = std::stoi(value());
    else if (args[i] == "--mask-sigma") options.handfit.mask_sigma_px = std::stod(value());
    else if (args[i] == "--outline-points") options.handfit.outline_points_per_view = std::stoi(value());
    else if (args[i] == "--loss-sigmas") options.handfit.loss_scale_sigmas = std::stod(value());
    else if (args[i] == "--max-interval") options.handfit.max_interval_deg = std::stod(value());
    else if (args[i] == "--set") settings.push_back(value());
    else if (args[i] == "--true-landmarks") true_landmarks = value();
    else if (args[i] == "--drop-occluded") drop_occluded = value();
    else if (out.empty()) out = args[i];
    else workspaces.push_back(args[i]);
  }
  if (out.empty() || workspaces.empty()) {
    std::fprintf(stderr, "usage: bench_rescore OUT WORKSPACE... [--methods T+R,...] [--no-offsets] [--masks] [--cloud] "
                         "[--loss-sigmas K] [--max-interval DEG] [--true-landmarks COHORT] [--drop-occluded COHORT] "
                         "[--set PATH=VALUE]...\n");
    return 2;
  }
  hs::set_options(options, settings);
  std::filesystem::create_directories(out);
  std::map<std::string, std::vector<hs::MeasuredAngle>> tables;
  std::ostringstream timing, fits;
  timing << "subject,method,seconds\n";
  fits << "subject,method,fitted,sigma_px,observations,outliers,iterations,offsets,median_width_deg,median_error_px,outline_points,cloud_points\n";
  for (const auto& workspace : workspaces) {
    hs::WorkspaceSubject s = hs::load_workspace_subject(workspace);
    if (!true_landmarks.empty()) use_true_landmarks(true_landmarks, s);
    const auto field = hs::cloud_density(s.inputs);
    for (const hs::EstimationMethod& m : methods) {
      const auto start = std::chrono::steady_clock::now();
      const hs::HandEstimate estimate =
          drop_occluded.empty()
              ? hs::estimate_from_inputs(s.inputs, m.triangulation, m.refinement, field.get(), s.hand, options)
              : hs::estimate_hand(m.triangulation, m.refinement, s.inputs.registered.views,
                                  visible_observations(drop_occluded, s), s.inputs.masks, s.inputs.hand_points,
                                  field.get(), s.hand, options);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      for (auto d : {hs::AngleDefinition::kAnatomical, hs::AngleDefinition::kPaper}) {
        auto rows = hs::angle_rows(estimate, d, s.hand, s.name);
        auto& table = tables[hs::method_name(m.triangulation, m.refinement, d)];
        table.insert(table.end(), rows.begin(), rows.end());
      }
      if (estimate.fit) {
        const auto& f = *estimate.fit;
        std::vector<double> widths;
        for (const auto& i : f.intervals) {
          if (i.definition == hs::AngleDefinition::kAnatomical) widths.push_back(i.high_deg - i.low_deg);
        }
        fits << s.name << ',' << hs::refinement_name(m.refinement) << ',' << f.fitted << ','
             << f.landmark_sigma_px << ',' << f.observations << ',' << f.outliers << ',' << f.iterations << ',';
        for (double o : f.parameters.offsets) fits << o << ' ';
        fits << ',' << (widths.empty() ? 0.0 : hs::median(widths)) << ',';
        for (double e : f.median_error_px) fits << e << ' ';
        fits << ',' << f.outline_points << ',' << f.cloud_points << '\n';
      }
      timing << s.name << ',' << hs::triangulation_name(m.triangulation) << '+'
             << hs::refinement_name(m.refinement) << ',' << seconds << '\n';
      std::fprintf(stderr, "%s %s+%s %.2f s\n", s.name.c_str(),
                   std::string(hs::triangulation_name(m.triangulation)).c_str(),
                   std::string(hs::refinement_name(m.refinement)).c_str(), seconds);
    }
  }
  for (const auto& [name, rows] : tables) hs::write_angles_csv(rows, out / (name + ".csv"));
  std::ofstream(out / "timing.csv") << timing.str();
  std::ofstream(out / "handfit.csv") << fits.str();
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hs::bench::bench_main("bench_rescore", run, argc, argv); }
