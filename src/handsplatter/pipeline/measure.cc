#include "handsplatter/pipeline/measure.h"

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/image.h"
#include "handsplatter/core/log.h"
#include "handsplatter/core/progress.h"
#include "handsplatter/hands/hands_json.h"
#include "handsplatter/io/splat_ply.h"
#include "handsplatter/pipeline/angle_rows.h"
#include "handsplatter/pipeline/ingest.h"
#include "handsplatter/video/video_file.h"
#include "handsplatter/pipeline/joint_inputs.h"
#include "handsplatter/pipeline/registered_views.h"
#include "handsplatter/pipeline/report_figures.h"
#include "handsplatter/pipeline/workspace.h"
#include "handsplatter/reconstruct/capture_spread.h"
#include "handsplatter/report/measure_report.h"
#include "handsplatter/splat/sh.h"

namespace hs {

void MeasureOptions::check() const {
  if (max_size < 256) throw OptionError("the working image size must be at least 256", &max_size, "MeasureOptions::max_size");
  if (colmap_model && transforms) {
    throw OptionError("give camera poses once: a COLMAP model or a transforms.json, not both", &transforms, "MeasureOptions::transforms");
  }
  if (min_registered < 3) throw OptionError("at least 3 registered views are needed", &min_registered, "MeasureOptions::min_registered");
  landmarker.check();
  video.check();
  colmap.check();
  grabcut.check();
  carve.check();
  joints.qc.check();
  joints.paper.check();
  joints.robust.check();
  joints.hill_climb.check();
  joints.finger_fit.check();
  joints.handfit.check();
  train.validate();
}

bool MeasureOptions::needs_cloud() const {
  // The results compute the hand fit beside the chosen method, so its cloud term counts too.
  return splats || splat_ply || method_needs_cloud(triangulation, refinement, joints) ||
         joints.handfit.use_cloud;
}

namespace {

using nlohmann::json;

// A video file rather than a folder of photos. A file that is neither is the folder reader's
// error to report (ingest.h: "not a folder").
bool is_video_input(const std::filesystem::path& input) {
  std::error_code ec;
  return std::filesystem::is_regular_file(input, ec) && has_video_extension(input);
}

json path_digest(const std::optional<std::filesystem::path>& path) {
  if (!path) return nullptr;
  std::error_code ec;
  if (std::filesystem::is_directory(*path, ec)) {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(*path)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    return files_digest(files);
  }
  return files_digest({*path});
}

}  // namespace

std::vector<StageParameters> stage_parameters(const MeasureOptions& o) {
  // A file the user brings counts by its content: a replaced masks folder re-runs the masks.
  return {{"images", {{"max_size", o.max_size}, {"video", o.video}}},
          {"poses",
           {{"colmap_model", path_digest(o.colmap_model)},
            {"transforms", path_digest(o.transforms)},
            {"colmap", o.colmap},
            {"min_registered", o.min_registered}}},
          // The hand, when given, picks each view's hand among those the landmarker found.
          {"landmarks",
           {{"landmarker", o.landmarker}, {"hand", o.hand}, {"recover", o.recover}, {"recovery", o.recovery}}},
          {"masks", {{"masks", path_digest(o.masks)}, {"grabcut", o.grabcut}}},
          {"splats", {{"splat_ply", path_digest(o.splat_ply)}, {"train", o.train}, {"train_size", o.train_size}}},
          {"cloud", {{"carve", o.carve}}},
          {"results",
           {{"subject", o.subject},
            // Which methods angles_all.csv holds; the splat stage itself does not change with it.
            {"splats", o.splats},
            {"joints", o.joints},
            {"triangulation", o.triangulation},
            {"refinement", o.refinement},
            {"definition", o.definition}}}};
}

std::vector<StageKey> stage_keys(const MeasureOptions& options, const std::string& photos_digest) {
  std::vector<StageKey> keys;
  std::string upstream = photos_digest;
  for (const auto& stage : stage_parameters(options)) {
    upstream = stage_key(stage.stage, stage.parameters, {upstream});
    keys.push_back({stage.stage, upstream});
  }
  return keys;
}

namespace {

// What a run writes beside its stages. The last run's are removed before a run starts, so that
// a run that fails (e.g. two hands in the photos) leaves no results that look like its own; the
// stages stay, for reuse.
constexpr const char* kResultJson = "result.json";
constexpr const char* kReportHtml = "report.html";
constexpr const char* kAnglesCsv = "angles.csv";
constexpr const char* kAnglesAllCsv = "angles_all.csv";
constexpr const char* kJointsPly = "joints.ply";
constexpr std::array<const char*, 5> kResultFiles = {kResultJson, kReportHtml, kAnglesCsv,
                                                      kAnglesAllCsv, kJointsPly};

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Everything a run needs between stages, loaded from the workspace when a stage is skipped.
struct RunState {
  Workspace workspace;
  IngestedPhotos photos;
  std::optional<TakenFrames> video;     // when the input is a video: the frames taken
  JointInputs joint;                    // registered views, landmarks, masks, hand cloud
  std::vector<cv::Mat> images;          // undistorted RGB, one per registered view
  SplatCloud splats;
  std::vector<ReportFigure> figures;     // for report.html, made with the results
  std::vector<std::array<std::uint8_t, 3>> cloud_rgb;  // the hand cloud's colours, for its 3-D view
  SplatCloud hand_splats;                              // the carved splats, for the same view
  std::map<std::string, double> timings;
  std::map<std::string, bool> reused;  // stage -> whether this run found it current and skipped it
  json stages = json::object();
  std::vector<StageKey> keys;          // stage_keys of this run's options and photos
  explicit RunState(const std::filesystem::path& out) : workspace(out) {}

  const std::string& key(const std::string& stage) const {
    for (const auto& k : keys) {
      if (k.stage == stage) return k.key;
    }
    throw std::logic_error("no key for stage " + stage);
  }
};

// What every stage shares: reused when its folder holds the stage's key; else `build(dir)`
// fills a fresh partial folder and returns the summary committed with it. Either way the reuse
// and the summary are recorded for result.json. Returns whether the stage was reused.
template <typename Build>
bool run_stage(RunState& s, const std::string& name, Build&& build) {
  const std::string& key = s.key(name);
  const bool reused = s.workspace.is_current(name, key);
  s.reused[name] = reused;
  if (!reused) {
    const json summary = build(s.workspace.begin(name));
    s.workspace.commit(name, key, summary);
  }
  s.stages[name] = s.workspace.summary(name);
  return reused;
}

// A stage this run does not need: recorded as such, and an older folder of it that no longer
// follows from this run's inputs removed, so the workspace never holds a stage that looks
// current but is not (sweep and the re-scoring bench read the cloud when it is there).
void skip_stage(RunState& s, const std::string& name, const std::string& why) {
  if (!s.workspace.is_current(name, s.key(name))) {
    std::filesystem::remove_all(s.workspace.stage_dir(name));
  }
  s.stages[name] = {{"skipped", why}};
}

// ---- images -------------------------------------------------------------------------------
void stage_images(RunState& s, const std::filesystem::path& photos, bool video, const MeasureOptions& o) {
  const bool reused = run_stage(s, "images", [&](const std::filesystem::path& dir) -> json {
    if (!video) {
      s.photos = ingest_photos(photos, dir, o.max_size);
      return {{"names", s.photos.names}, {"width", s.photos.width}, {"height", s.photos.height},
              {"skipped", s.photos.skipped}};
    }
    const TakenFrames taken = take_frames(photos, dir, o.max_size, o.video);
    std::vector<std::string> names;
    for (const TakenFrame& f : taken.frames) names.push_back(f.name);
    return {{"names", names}, {"width", taken.width}, {"height", taken.height},
            {"skipped", json::array()}, {"video", taken}};
  });
  const json& summary = s.stages["images"];
  if (reused || video) {
    s.photos.names = summary["names"].get<std::vector<std::string>>();
    s.photos.width = summary["width"];
    s.photos.height = summary["height"];
    s.photos.skipped = summary["skipped"].get<std::vector<std::string>>();
  }
  if (video) {
    s.video = summary.at("video").get<TakenFrames>();
    s.photos.sources.assign(s.photos.names.size(), photos);
  }
  log_info("images: " + std::to_string(s.photos.names.size()) + (video ? " frames" : " photos") +
           " at " + std::to_string(s.photos.width) + "x" + std::to_string(s.photos.height));
}

// ---- poses --------------------------------------------------------------------------------
void stage_poses(RunState& s, const MeasureOptions& o) {
  const auto images_dir = s.workspace.stage_dir("images");
  run_stage(s, "poses", [&](const std::filesystem::path& dir) {
    ColmapModel model;
    std::string source;
    json sfm = json::object();
    if (o.colmap_model) {
      model = read_colmap_model(*o.colmap_model);
      source = "colmap model " + o.colmap_model->string();
    } else if (o.transforms) {
      model = model_from_transforms(read_transforms_json(*o.transforms));
      source = "transforms " + o.transforms->string();
    } else {
      log_info("poses: running COLMAP on " + std::to_string(s.photos.names.size()) + " images");
      // A video's frames are one sweep: their times let the runner tell a fold from the sweep.
      std::vector<double> sweep_times;
      if (s.video) {
        std::map<std::string, double> time_of;
        for (const TakenFrame& frame : s.video->frames) time_of[frame.name] = frame.time_s;
        for (const std::string& name : s.photos.names) {
          const auto it = time_of.find(name);
          if (it == time_of.end()) throw Error("a frame the video stage did not take", (images_dir / name).string());
          sweep_times.push_back(it->second);
        }
      }
      SfmResult sfm_result = run_colmap(images_dir, s.photos.names, dir / "colmap", o.colmap, sweep_times);
      sfm = {{"colmap_first_registered", sfm_result.first_registered},
             {"colmap_retries", sfm_result.retries},
             {"colmap_matched_pairs", sfm_result.matched_pairs},
             {"colmap_all_pairs", sfm_result.widened},
             {"colmap_finer_features", sfm_result.finer},
             {"colmap_folded_models", sfm_result.folded}};
      model = std::move(sfm_result.model);
      source = "colmap";
    }
    s.joint.registered = register_views(model, images_dir, s.photos.names, s.photos.width,
                                  s.photos.height, dir, o.min_registered);
    json summary = {{"source", source}, {"registered", s.joint.registered.names.size()},
                    {"total", s.photos.names.size()}};
    summary.update(sfm);
    return summary;
  });
  s.joint.registered = load_registered_views(s.workspace.stage_dir("poses"));
  for (const auto& name : s.joint.registered.names) {
    s.images.push_back(read_image_rgb(s.workspace.stage_dir("poses") / "images" / name));
    s.joint.image_width.push_back(s.images.back().cols);
    s.joint.image_height.push_back(s.images.back().rows);
  }
}

// ---- landmarks ----------------------------------------------------------------------------
using HandPoints = std::array<std::optional<Eigen::Vector3d>, 21>;

// The hand triangulated from the views that have it (points no two views agree on missing).
HandPoints triangulate_found(const RunState& s, const MeasureOptions& o) {
  HandPoints joints;
  const std::vector<ViewObservation> found = view_observations(s.joint);
  if (found.size() < 2) return joints;
  const auto by_landmark = observations_by_landmark(found);
  for (int l = 0; l < 21; ++l) {
    const auto t = triangulate_robust(s.joint.registered.views, by_landmark[l], o.joints.robust);
    if (t.valid) joints[l] = t.position;
  }
  return joints;
}

// `joints` in view v's pixels; none unless all 21 are there and in front of its camera.
std::optional<std::array<Eigen::Vector2d, 21>> project_hand(const RunState& s, const HandPoints& joints,
                                                            std::size_t v) {
  std::array<Eigen::Vector2d, 21> projected;
  for (int l = 0; l < 21; ++l) {
    const auto pixel = joints[l] ? project_into_image(s.joint.registered.views[v], *joints[l]) : std::nullopt;
    if (!pixel) return std::nullopt;
    projected[l] = *pixel;
  }
  return projected;
}

// Views whose only hand MediaPipe called the other side's, but whose landmarks lie on the
// subject's hand as the other views place it, keep that hand (view_landmarks.h).
void adopt_mislabelled_views(RunState& s, SubjectHand& chosen, const MeasureOptions& o) {
  if (chosen.others == 0) return;
  s.joint.landmarks = chosen.views;
  const HandPoints joints = triangulate_found(s, o);
  for (std::size_t v = 0; v < chosen.views.size(); ++v) {
    if (!chosen.other_side[v]) continue;
    const auto projected = project_hand(s, joints, v);
    const ViewLandmarks candidate{LandmarkSource::kDetected, *chosen.other_side[v]};
    if (projected && agrees_with_projection(*projected, candidate.pixels(s.images[v].cols, s.images[v].rows))) {
      chosen.adopt_other_side(v);
    }
  }
}

// Projection recovery: the hand triangulated from the views that have it, projected into a view
// that has not, gives the crop to try there.
int recover_by_projection(RunState& s, ViewLandmarkFinder& finder, const MeasureOptions& o) {
  const HandPoints joints = triangulate_found(s, o);
  int recovered = 0;
  for (std::size_t v = 0; v < s.joint.landmarks.size(); ++v) {
    if (s.joint.landmarks[v].found()) continue;
    const auto projected = project_hand(s, joints, v);
    if (!projected) continue;
    const auto rect = hands::rect_from_landmarks(*projected, s.images[v].cols, s.images[v].rows);
    ViewLandmarks result = finder.run_on_rect(s.images[v], rect, LandmarkSource::kFromProjection,
                                              o.recovery.min_presence);
    if (result.found()) {
      s.joint.landmarks[v] = std::move(result);
      ++recovered;
    }
  }
  return recovered;
}

void stage_landmarks(RunState& s, const std::filesystem::path& photos, const MeasureOptions& o) {
  const std::size_t n = s.joint.registered.names.size();
  const bool reused = run_stage(s, "landmarks", [&](const std::filesystem::path& dir) -> json {
    ViewLandmarkFinder finder(o.landmarker);
    s.joint.landmarks.assign(n, {});
    Progress progress("landmarks", n);
    std::vector<std::vector<hands::Hand>> detections(n);
    int with_hands = 0;
    for (std::size_t v = 0; v < n; ++v) {
      detections[v] = finder.detect(s.images[v]);
      if (!detections[v].empty()) ++with_hands;
      progress.update(v + 1, std::to_string(with_hands) + " found");
    }
    progress.finish();
    SubjectHand chosen = choose_subject_hand(detections, o.hand);
    adopt_mislabelled_views(s, chosen, o);
    check_one_hand(chosen, s.joint.registered.names, photos.string());
    s.joint.landmarks = std::move(chosen.views);
    const int detected = chosen.detected;
    const std::string other_side(handedness_name(other_hand(chosen.hand)));
    if (chosen.relabelled > 0) {
      log_info(std::to_string(chosen.relabelled) + " views kept a hand MediaPipe called " + other_side +
               ": its landmarks lie on the subject's hand as the other views place it");
    }
    if (chosen.others > 0) {
      log_warning(std::to_string(chosen.others) + " views found only a " + other_side +
                  " hand, not the subject's: counted as missed");
    }
    int from_neighbours = 0, from_projection = 0;
    if (o.recover) {
      from_neighbours = finder.recover_from_neighbours(s.images, s.joint.landmarks, o.recovery);
      from_projection = recover_by_projection(s, finder, o);
    }
    std::string lines;
    json sources = json::object();
    for (std::size_t v = 0; v < n; ++v) {
      hands::ImageLandmarks entry{s.joint.registered.names[v], s.images[v].cols, s.images[v].rows, {}};
      if (s.joint.landmarks[v].found()) entry.hands.push_back(s.joint.landmarks[v].hand);
      lines += hands::to_json_line(entry) + "\n";
      sources[s.joint.registered.names[v]] = {
          {"source", landmark_source_name(s.joint.landmarks[v].source)},
          {"presence", s.joint.landmarks[v].found() ? s.joint.landmarks[v].hand.presence : 0.0f},
          {"handedness", s.joint.landmarks[v].found() ? s.joint.landmarks[v].hand.handedness.label : ""},
          {"handedness_score", s.joint.landmarks[v].found() ? s.joint.landmarks[v].hand.handedness.score : 0.0f}};
    }
    write_text_atomic(dir / "landmarks.jsonl", lines);
    write_text_atomic(dir / "sources.json", sources.dump(2) + "\n");
    const int found = detected + from_neighbours + from_projection;
    if (found == 0) {
      throw Error("no hand found in any of the " + std::to_string(n) +
                      " views (is the hand in the photos, well lit, not cut off?)",
                  s.workspace.root().string());
    }
    return {{"views", n}, {"detected", detected}, {"relabelled", chosen.relabelled},
            {"recovered_from_neighbours", from_neighbours},
            {"recovered_from_projection", from_projection}};
  });
  if (reused) {
    s.joint.landmarks = load_view_landmarks(s.workspace.stage_dir("landmarks"), s.joint.registered.names);
  }
  const json& summary = s.stages["landmarks"];
  log_info("landmarks: hand found in " + std::to_string(summary["detected"].get<int>()) +
           " views by detection, " + std::to_string(summary["recovered_from_neighbours"].get<int>()) +
           " recovered from neighbours, " +
           std::to_string(summary["recovered_from_projection"].get<int>()) +
           " by projection, of " + std::to_string(n));
}

// ---- masks --------------------------------------------------------------------------------
void stage_masks(RunState& s, const MeasureOptions& o) {
  const std::size_t n = s.joint.registered.names.size();
  run_stage(s, "masks", [&](const std::filesystem::path& dir) -> json {
    Progress progress("masks", n);
    int made = 0;
    for (std::size_t v = 0; v < n; ++v) {
      const std::string& name = s.joint.registered.names[v];
      cv::Mat mask;
      if (o.masks) {
        const auto path = *o.masks / name;
        if (std::filesystem::exists(path)) {
          mask = read_mask(path);
          if (mask.size() != s.images[v].size()) {
            throw Error("mask is " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows) +
                            ", its view " + std::to_string(s.images[v].cols) + "x" +
                            std::to_string(s.images[v].rows),
                        path.string());
          }
        }
      } else if (s.joint.landmarks[v].found()) {
        mask = segment_hand(s.images[v], s.joint.landmarks[v].pixels(s.images[v].cols, s.images[v].rows),
                            o.grabcut);
      }
      if (!mask.empty()) {
        write_image(dir / name, mask);
        ++made;
      }
      progress.update(v + 1);
    }
    progress.finish();
    if (made == 0) throw Error("no view has a hand mask", o.masks ? o.masks->string() : "masks");
    return {{"views_with_mask", made}, {"views", n}};
  });
  s.joint.masks.assign(n, cv::Mat());
  for (std::size_t v = 0; v < n; ++v) {
    const auto path = s.workspace.stage_dir("masks") / s.joint.registered.names[v];
    if (std::filesystem::exists(path)) s.joint.masks[v] = read_mask(path);
  }
}

// ---- splats ------------------------------------------------------------------------------
void stage_splats(RunState& s, const MeasureOptions& o) {
  const bool reused = run_stage(s, "splats", [&](const std::filesystem::path& dir) -> json {
    if (o.splat_ply) {
      s.splats = read_splat_ply(*o.splat_ply);
    } else {
      splat::Dataset data;
      for (std::size_t v = 0; v < s.images.size(); ++v) {
        const double scale = std::min(
            1.0, static_cast<double>(o.train_size) / std::max(s.images[v].cols, s.images[v].rows));
        const cv::Size size(static_cast<int>(std::lround(s.images[v].cols * scale)),
                            static_cast<int>(std::lround(s.images[v].rows * scale)));
        splat::Frame frame;
        frame.name = s.joint.registered.names[v];
        frame.view = splat::make_view(s.joint.registered.views[v].camera,
                                      s.joint.registered.views[v].cam_from_world, frame.name)
                         .resized(size.width, size.height);
        cv::resize(s.images[v], frame.rgb, size, 0, 0, cv::INTER_AREA);
        // A view without a mask cannot be trained with the others' random backgrounds.
        if (s.joint.masks[v].empty()) continue;
        cv::resize(s.joint.masks[v], frame.mask, size, 0, 0, cv::INTER_NEAREST);
        data.frames.push_back(std::move(frame));
      }
      // No colours: the trainer samples the photos at the points (COLMAP's are not kept here).
      data.points = s.joint.registered.sfm_points;
      splat::TrainOptions train = o.train;
      train.holdout_every = 0;  // every view serves the measurement
      Progress progress("splats", train.iterations);
      splat::TrainStats stats;
      s.splats = splat::train(data, train, &stats,
                              [&](int step, double loss, std::size_t splats, double rate) {
                                char detail[96];
                                std::snprintf(detail, sizeof detail, "loss %.4f  %zu splats  %.1f it/s",
                                              loss, splats, rate);
                                progress.update(step + 1, detail);
                              });
      progress.finish();
    }
    write_splat_ply(s.splats, dir / "splats.ply");
    return {{"splats", s.splats.size()}, {"source", o.splat_ply ? o.splat_ply->string() : "trained"}};
  });
  if (reused) s.splats = read_splat_ply(s.workspace.stage_dir("splats") / "splats.ply");
}

// ---- cloud --------------------------------------------------------------------------------
// A splat's view-independent colour (its DC term, 3DGS's mapping) as 8-bit RGB.
std::array<std::uint8_t, 3> dc_colour(const float* dc) {
  std::array<std::uint8_t, 3> rgb{};
  for (int c = 0; c < 3; ++c) {
    const float value = 0.5f + static_cast<float>(splat::kShC0) * dc[c];
    rgb[c] = static_cast<std::uint8_t>(std::clamp(value, 0.0f, 1.0f) * 255.0f + 0.5f);
  }
  return rgb;
}

void stage_cloud(RunState& s, const MeasureOptions& o) {
  run_stage(s, "cloud", [&](const std::filesystem::path& dir) -> json {
    std::vector<Eigen::Vector3f> means(s.splats.size());
    std::vector<float> opacity(s.splats.size());
    for (std::size_t i = 0; i < s.splats.size(); ++i) {
      means[i] = {s.splats.means[3 * i], s.splats.means[3 * i + 1], s.splats.means[3 * i + 2]};
      opacity[i] = 1.0f / (1.0f + std::exp(-s.splats.opacity_logits[i]));
    }
    // Views without a mask cannot vouch either way: carve with the others.
    std::vector<PosedCamera> views;
    std::vector<cv::Mat> masks;
    for (std::size_t v = 0; v < s.joint.masks.size(); ++v) {
      if (s.joint.masks[v].empty()) continue;
      views.push_back(s.joint.registered.views[v]);
      masks.push_back(s.joint.masks[v]);
    }
    const auto kept = carve_points(means, opacity, views, masks, o.carve);
    std::vector<Eigen::Vector3f> hand;
    std::vector<std::array<std::uint8_t, 3>> colours;
    for (std::size_t i : kept) {
      hand.push_back(means[i]);
      colours.push_back(dc_colour(&s.splats.sh[i * s.splats.sh_coeffs() * 3]));
    }
    if (hand.size() < 100) {
      throw Error("only " + std::to_string(hand.size()) + " of " + std::to_string(means.size()) +
                      " splats lie inside the hand masks (segmentation or poses failed?)",
                  s.workspace.stage_dir("masks").string());
    }
    write_point_ply(hand, colours, dir / "hand_points.ply");
    // The hand's own splats (view-independent colour only), for the report's 3-D view and any
    // splat viewer: the hand without the table.
    SplatCloud kept_splats;
    kept_splats.resize(kept.size());
    const int k = s.splats.sh_coeffs();
    for (std::size_t j = 0; j < kept.size(); ++j) {
      const std::size_t i = kept[j];
      std::copy_n(&s.splats.means[3 * i], 3, &kept_splats.means[3 * j]);
      std::copy_n(&s.splats.log_scales[3 * i], 3, &kept_splats.log_scales[3 * j]);
      std::copy_n(&s.splats.rotations[4 * i], 4, &kept_splats.rotations[4 * j]);
      kept_splats.opacity_logits[j] = s.splats.opacity_logits[i];
      std::copy_n(&s.splats.sh[i * k * 3], 3, &kept_splats.sh[j * 3]);
    }
    write_splat_ply(kept_splats, dir / "hand_splats.ply");
    return {{"points", hand.size()}, {"splats", means.size()}};
  });
  s.joint.hand_points.clear();
  const std::filesystem::path cloud_dir = s.workspace.stage_dir("cloud");
  read_point_ply(cloud_dir / "hand_points.ply", s.joint.hand_points, s.cloud_rgb);
  s.joint.has_cloud = true;
  // A workspace from before the hand's splats were kept has only the points.
  if (std::filesystem::exists(cloud_dir / "hand_splats.ply")) {
    s.hand_splats = read_splat_ply(cloud_dir / "hand_splats.ply");
  }
}

// The hand cloud and its splats as the report's 3-D view takes them.
ReportCloud report_cloud(const RunState& s) {
  ReportCloud cloud{s.joint.hand_points, s.cloud_rgb, {}};
  const SplatCloud& h = s.hand_splats;
  for (std::size_t i = 0; i < h.size(); ++i) {
    ReportSplat r;
    r.position = {h.means[3 * i], h.means[3 * i + 1], h.means[3 * i + 2]};
    for (int a = 0; a < 3; ++a) r.scale[a] = std::exp(h.log_scales[3 * i + a]);
    r.rotation = {h.rotations[4 * i], h.rotations[4 * i + 1], h.rotations[4 * i + 2],
                  h.rotations[4 * i + 3]};
    const std::array<std::uint8_t, 3> rgb = dc_colour(&h.sh[3 * i]);
    std::copy(rgb.begin(), rgb.end(), r.rgba.begin());
    const float alpha = 1.0f / (1.0f + std::exp(-h.opacity_logits[i]));
    r.rgba[3] = static_cast<std::uint8_t>(alpha * 255.0f + 0.5f);
    cloud.splats.push_back(r);
  }
  return cloud;
}

// ---- joints and results -------------------------------------------------------------------
Handedness decide_handedness(const RunState& s, const MeasureOptions& o) {
  return o.hand ? *o.hand : voted_handedness(s.joint.landmarks);
}

// The photo folder's name, or its parent's when it is called "images" (SUBJECT/images, the
// layout COLMAP and nerfstudio use), so that a subject is not called "images".
std::string default_subject(const std::filesystem::path& photos, bool video) {
  if (video) return photos.stem().string();
  const std::string name = photos.filename().string();
  if (name == "images" && photos.has_parent_path() && !photos.parent_path().filename().empty()) {
    return photos.parent_path().filename().string();
  }
  return name;
}

ResultPoint result_point(const PointEstimate& p) {
  ResultPoint r{.excluded = p.excluded,
                .qc = p.qc,
                .views_used = p.triangulated.views_used,
                .mask_agreement = p.mask_agreement,
                .hill_climb_steps = p.hill_climb.steps};
  if (p.triangulated.valid) {
    r.reprojection_px = p.triangulated.mean_reprojection_px;
    r.position = {p.position.x(), p.position.y(), p.position.z()};
    r.triangulated = {p.triangulated.position.x(), p.triangulated.position.y(),
                      p.triangulated.position.z()};
  }
  return r;
}

ResultAngle result_angle(const MeasuredAngle& r) {
  return {.finger = std::string(finger_name(r.joint.finger)),
          .joint = std::string(joint_name(r.joint.joint)),
          .angle_deg = r.angle_deg,
          .ci95_low = r.ci95_low,
          .ci95_high = r.ci95_high,
          .sd_views_deg = r.sd_views_deg,
          .sd_shared_deg = r.sd_shared_deg,
          .method = r.method,
          .views = r.views,
          .qc = std::string(handfit::verdict_name(r.qc)),
          .why = r.why};
}

// The capture's own checks (report/measure_result.h ResultCapture), each problem also a warning:
// the cameras' spread, and the detections with the joint estimation's own test and words.
ResultCapture capture_check(const RunState& s, const CaptureSpread& spread, const MeasureOptions& o) {
  const DetectedViews found = detected_views(observations_by_landmark(view_observations(s.joint)));
  ResultCapture capture{.views = spread.views, .positions = spread.positions,
                        .arc_deg = spread.arc_deg, .detected = found.detected, .problems = {}};
  if (const auto problem = capture_problem(spread)) capture.problems.push_back(*problem);
  if (const auto problem = too_few_detections(found, spread.views, o.joints.qc.min_detected_views)) {
    capture.problems.push_back(*problem);
  }
  for (const std::string& p : capture.problems) log_warning("capture: " + p);
  return capture;
}

MeasureResult stage_results(RunState& s, const MeasureOptions& o, const std::filesystem::path& photos) {
  const std::unique_ptr<DensityField> field = cloud_density(s.joint);
  const Handedness handedness = decide_handedness(s, o);
  const std::string subject = o.subject.empty() ? default_subject(photos, s.video.has_value()) : o.subject;

  std::vector<MeasuredAngle> all_rows, default_rows;
  MeasureResult result;
  HandEstimate default_estimate;
  for (Triangulation t : {Triangulation::kPaper, Triangulation::kRobust}) {
    for (Refinement r : all_refinements()) {
      if (!s.joint.has_cloud && method_needs_cloud(t, r, o.joints)) continue;
      const HandEstimate estimate =
          estimate_from_inputs(s.joint, t, r, field.get(), handedness, o.joints);
      auto& points =
          result.points[std::string(triangulation_name(t)) + "+" + std::string(refinement_name(r))];
      for (const auto& p : estimate.points) points.push_back(result_point(p));
      for (AngleDefinition d : {AngleDefinition::kPaper, AngleDefinition::kAnatomical}) {
        auto rows = angle_rows(estimate, d, handedness, subject);
        if (t == o.triangulation && r == o.refinement && d == o.definition) default_rows = rows;
        all_rows.insert(all_rows.end(), rows.begin(), rows.end());
      }
      if (t == o.triangulation && r == o.refinement) default_estimate = estimate;
    }
  }
  const CaptureSpread spread = capture_spread(s.joint.registered.views);
  result.capture = capture_check(s, spread, o);
  // Cameras from too few places triangulate nothing a clinician may use, however well the
  // points happen to agree: every joint of every method says why.
  if (const auto problem = capture_problem(spread)) {
    for (auto* rows : {&all_rows, &default_rows}) {
      for (MeasuredAngle& row : *rows) {
        row.angle_deg.reset();
        row.qc = handfit::Verdict::kFailed;
        row.why = *problem;
      }
    }
  }
  const auto root = s.workspace.root();
  write_angles_csv(default_rows, root / kAnglesCsv);
  write_angles_csv(all_rows, root / kAnglesAllCsv);

  std::vector<Eigen::Vector3f> joints;
  std::vector<std::array<std::uint8_t, 3>> colours;
  for (const auto& p : default_estimate.points) {
    if (!p.triangulated.valid) continue;
    joints.push_back(p.position.cast<float>());
    colours.push_back(p.excluded ? std::array<std::uint8_t, 3>{255, 0, 0}
                                 : std::array<std::uint8_t, 3>{255, 0, 255});
  }
  write_point_ply(joints, colours, root / kJointsPly);
  s.figures = report_figures(s.joint, s.images, default_estimate);

  for (const auto& r : default_rows) result.angles.push_back(result_angle(r));
  for (std::size_t v = 0; v < s.joint.registered.names.size(); ++v) {
    result.views.push_back({.name = s.joint.registered.names[v],
                            .landmarks = std::string(landmark_source_name(s.joint.landmarks[v].source)),
                            .mask = !s.joint.masks[v].empty()});
  }
  result.subject = subject;
  result.hand = handedness_name(handedness);
  result.hand_source = o.hand ? "option" : "mediapipe";
  result.default_method = method_name(o.triangulation, o.refinement, o.definition);
  result.results_key = s.key("results");
  if (field) {
    const HandFrame& frame = field->frame();
    result.hand_frame = ResultHandFrame{
        .centroid = {frame.centroid.x(), frame.centroid.y(), frame.centroid.z()},
        .axis = {frame.axis.x(), frame.axis.y(), frame.axis.z()},
        .length = frame.length};
  }
  return result;
}

void remove_previous_results(const std::filesystem::path& root) {
  for (const char* name : kResultFiles) {
    std::error_code ec;
    std::filesystem::remove(root / name, ec);
    if (ec) throw Error("cannot remove the last run's results: " + ec.message(), (root / name).string());
  }
}

}  // namespace

MeasureResult run_measure(const std::filesystem::path& photos, const std::filesystem::path& out,
                          const MeasureOptions& options) {
  options.check();
  const auto photos_abs = std::filesystem::weakly_canonical(photos);
  const auto out_abs = std::filesystem::weakly_canonical(out);
  const bool video = is_video_input(photos_abs);
  // Never write into the user's photos: refuse an output inside (or equal to) the photo folder.
  if (is_within(out_abs, photos_abs)) {
    throw UsageError(video ? "the output folder must not be the video"
                                                : "the output folder must not be inside the photo folder",
                     out.string());
  }
  RunState s(out_abs);
  remove_previous_results(out_abs);
  std::vector<std::filesystem::path> candidates;
  if (video) {
    candidates.push_back(photos_abs);
  } else {
    for (const auto& p : candidate_photos(photos_abs)) {
      if (has_image_extension(p)) candidates.push_back(p);
    }
  }
  s.keys = stage_keys(options, files_digest(candidates));
  auto timed = [&](const char* name, auto&& stage) {
    const auto start = Clock::now();
    stage();
    s.timings[name] = seconds_since(start);
  };
  timed("images", [&] { stage_images(s, photos_abs, video, options); });
  timed("poses", [&] { stage_poses(s, options); });
  timed("landmarks", [&] { stage_landmarks(s, photos_abs, options); });
  timed("masks", [&] { stage_masks(s, options); });
  if (options.needs_cloud()) {
    timed("splats", [&] { stage_splats(s, options); });
    timed("cloud", [&] { stage_cloud(s, options); });
  } else {
    const std::string why = "not needed: the chosen method reads only the landmarks and masks";
    skip_stage(s, "splats", why);
    skip_stage(s, "cloud", why);
  }
  const auto start = Clock::now();
  MeasureResult result = stage_results(s, options, photos_abs);
  s.timings["joints_and_angles"] = seconds_since(start);
  result.photos = photos_abs.string();
  result.skipped_photos = s.photos.skipped;
  result.video = s.video;
  result.stages = s.stages;
  result.timings_s = s.timings;
  result.stages_reused = s.reused;
  result.options = options;
  write_text_atomic(out_abs / kResultJson, measure_result_text(result));
  write_text_atomic(out_abs / kReportHtml, measure_report_html(result, s.figures, report_cloud(s)));
  return result;
}

}  // namespace hs
