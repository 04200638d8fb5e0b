#include "handsplatter/sfm/colmap_runner.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>

#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/core/log.h"
#include "handsplatter/core/parallel.h"
#include "handsplatter/core/subprocess.h"
#include "handsplatter/sfm/sift_matching.h"

namespace hs {

void ColmapOptions::check() const {
  auto fail = [](const std::string& what, const void* field, const std::string& member) {
    throw OptionError(what, field, "ColmapOptions::" + member);
  };
  if (max_image_size < 100) fail("the SIFT image size cap is too small", &max_image_size, "max_image_size");
  if (max_features < 100) fail("at least 100 SIFT features per image are needed", &max_features, "max_features");
  if (exhaustive_up_to < 2) fail("exhaustive_up_to must be at least 2", &exhaustive_up_to, "exhaustive_up_to");
  if (upsample_below < 0) {
    fail("the size below which SIFT doubles the images must not be negative", &upsample_below, "upsample_below");
  }
  if (!(finer_peak_threshold >= 0 && finer_peak_threshold < 1)) {
    fail("the finer features' contrast threshold must be within 0-1", &finer_peak_threshold, "finer_peak_threshold");
  }
  if (!(fold_ratio > 1)) fail("the fold ratio must be over 1", &fold_ratio, "fold_ratio");
  if (!(fold_min_turn_deg_s >= 0)) {
    fail("the fold's least turn must not be negative", &fold_min_turn_deg_s, "fold_min_turn_deg_s");
  }
  if (neighbours < 1) fail("each image needs at least 1 neighbour to match", &neighbours, "neighbours");
  if (!(retry_below >= 0 && retry_below <= 1)) {
    fail("the registered fraction that triggers a retry must be within 0-1", &retry_below, "retry_below");
  }
  if (!(step_timeout_s > 0)) fail("the COLMAP step time limit must be positive", &step_timeout_s, "step_timeout_s");
  for (const ColmapRetry& retry : retries) {
    if (retry.min_inliers < 4) fail("a pose needs at least 4 inliers", &retry.min_inliers, "retries");
    if (!(retry.min_inlier_ratio > 0 && retry.min_inlier_ratio < 1)) {
      fail("a retry's inlier ratio must be within 0-1", &retry.min_inlier_ratio, "retries");
    }
  }
}

namespace fs = std::filesystem;

std::string_view colmap_matcher_name(ColmapMatcher matcher) {
  switch (matcher) {
    case ColmapMatcher::kAuto:
      return "auto";
    case ColmapMatcher::kExhaustive:
      return "exhaustive";
    case ColmapMatcher::kSequential:
      return "sequential";
  }
  return "auto";
}

std::optional<ColmapMatcher> colmap_matcher_from_name(std::string_view name) {
  for (ColmapMatcher m : {ColmapMatcher::kAuto, ColmapMatcher::kExhaustive, ColmapMatcher::kSequential}) {
    if (colmap_matcher_name(m) == name) return m;
  }
  return std::nullopt;
}

std::vector<std::pair<int, int>> neighbour_pairs(int n, int neighbours, bool wrap) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const int apart = wrap ? std::min(j - i, n - (j - i)) : j - i;
      if (apart <= neighbours) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

std::optional<CameraJump> sweep_jump(const ColmapModel& model, const std::vector<std::string>& image_names,
                                     const std::vector<double>& times, double ratio,
                                     double min_turn_deg_s) {
  if (times.size() != image_names.size()) throw Error("a sweep needs one time per image", "sweep_jump");
  // The viewing direction, not the whole rotation: a phone turned about its own axis (upright
  // again after passing over the top of the arc) rolls its picture, but its view does not jump.
  std::map<std::string, Eigen::Vector3d> view;
  for (const auto& [id, image] : model.images) {
    view[image.name] = image.cam_from_world.rotation.conjugate() * Eigen::Vector3d::UnitZ();
  }
  struct Step {
    int from, to;
    double turn_deg_s;
  };
  std::vector<Step> steps;
  int last = -1;
  const Eigen::Vector3d* before = nullptr;
  for (int k = 0; k < static_cast<int>(image_names.size()); ++k) {
    const auto it = view.find(image_names[k]);
    if (it == view.end()) continue;
    const Eigen::Vector3d& now = it->second;
    if (before) {
      const double turn = std::atan2(before->cross(now).norm(), before->dot(now)) * 180 / std::numbers::pi;
      // Two frames with one time stamp count as no turn.
      const double seconds = times[k] - times[last];
      steps.push_back({last, k, seconds > 0 ? turn / seconds : 0.0});
    }
    last = k;
    before = &now;
  }
  if (steps.size() < 2) return std::nullopt;
  std::vector<double> turns;
  for (const Step& step : steps) turns.push_back(step.turn_deg_s);
  std::nth_element(turns.begin(), turns.begin() + turns.size() / 2, turns.end());
  const double median = turns[turns.size() / 2];
  for (const Step& step : steps) {
    if (step.turn_deg_s > ratio * median && step.turn_deg_s > min_turn_deg_s) {
      return CameraJump{image_names[step.from], image_names[step.to], step.turn_deg_s, median};
    }
  }
  return std::nullopt;
}

namespace {

std::string describe_jump(const CameraJump& jump) {
  char text[256];
  std::snprintf(text, sizeof text, "the view turns at %.0f degrees a second from %s to %s, the sweep's median is %.0f",
                jump.turn_deg_s, jump.from.c_str(), jump.to.c_str(), jump.median_deg_s);
  return text;
}

class ColmapSession {
 public:
  ColmapSession(const ColmapOptions& options, std::filesystem::path workspace)
      : options_(options), workspace_(std::move(workspace)), log_(workspace_ / "colmap.log") {
    if (!find_executable(options_.binary)) {
      throw Error("COLMAP not found (install it with `bash scripts/setup.sh`)", options_.binary);
    }
  }

  // Runs one COLMAP command; a failure is an hs::Error quoting the log, except, when
  // `may_find_nothing`, COLMAP's own "failed" exit (1, not a signal) of a mapper that found no
  // initial pair: a warning, and the caller's retries go on from the models there are.
  void step(const std::string& command, std::vector<std::string> args, bool may_find_nothing = false) {
    log_verbose("colmap " + command);
    {
      std::ofstream log(log_, std::ios::app);
      log << "\n=== colmap " << command << " ===\n";
    }
    args.insert(args.begin(), {options_.binary, command});
    // Qt must not look for a display: COLMAP links it even for the command-line tools. glog
    // writes a file per step (Ceres's messages among them) into /tmp unless told where: beside
    // our log. GLOG_logtostderr does not stop those files.
    const ProcessResult result = run_process(
        args, log_,
        {{"QT_QPA_PLATFORM", "offscreen"}, {"GLOG_log_dir", workspace_.string()}},
        options_.step_timeout_s);
    if (!result.started) throw Error("cannot run COLMAP", options_.binary);
    if (result.timed_out) {
      char limit[32];
      std::snprintf(limit, sizeof limit, "%g", options_.step_timeout_s);
      throw Error("colmap " + command + " did not finish within " + limit +
                      " s and was stopped (hung?); its log ends:\n" + tail_of_file(log_, 8),
                  log_.string());
    }
    if (result.exit_code == 1 && may_find_nothing) {
      log_warning("colmap " + command + " built no model (" + tail_of_file(log_, 1) + ")");
      return;
    }
    if (result.exit_code != 0) {
      throw Error("colmap " + command + " failed with exit code " +
                      std::to_string(result.exit_code) + "; its log ends:\n" +
                      tail_of_file(log_, 8),
                  log_.string());
    }
  }

  const std::filesystem::path& log() const { return log_; }

 private:
  const ColmapOptions& options_;
  std::filesystem::path workspace_;
  std::filesystem::path log_;
};

}  // namespace

SfmResult run_colmap(const std::filesystem::path& image_folder,
                     const std::vector<std::string>& image_names,
                     const std::filesystem::path& workspace, const ColmapOptions& options,
                     const std::vector<double>& sweep_times) {
  options.check();
  const bool sweep = !sweep_times.empty();
  if (sweep && sweep_times.size() != image_names.size()) {
    throw Error("a sweep needs one time per image", image_folder.string());
  }
  if (image_names.size() < 2) throw Error("COLMAP needs at least 2 images", image_folder.string());
  std::filesystem::create_directories(workspace);
  const auto database = workspace / "database.db";
  const auto features = workspace / "features.db";
  const auto retry_database = workspace / "database_retry.db";
  const auto sparse = workspace / "sparse";
  const auto list = workspace / "image_list.txt";
  // A re-run starts over: COLMAP would otherwise add to the old database and models.
  for (const auto& old : {database, features, retry_database, workspace / "database_finer.db",
                          workspace / "database_finer_guided.db"}) {
    fs::remove(old);
  }
  for (const auto& entry : fs::directory_iterator(workspace)) {
    if (entry.path().filename().string().starts_with("sparse")) fs::remove_all(entry.path());
  }
  {
    std::ofstream out(list);
    for (const auto& name : image_names) out << name << "\n";
    if (!out) throw Error("cannot write the image list", list.string());
  }
  ColmapSession colmap(options, workspace);
  const cv::Mat first = read_image_rgb(image_folder / image_names.front());
  const int sift_side = std::min(std::max(first.cols, first.rows), options.max_image_size);
  const int first_octave = sift_side < options.upsample_below ? -1 : 0;
  const std::string threads = std::to_string(options.threads);
  auto extract = [&](const fs::path& db, int octave, double peak_threshold) {
    std::vector<std::string> args = {
        "--database_path", db.string(), "--image_path", image_folder.string(),
        "--image_list_path", list.string(), "--ImageReader.single_camera", "1",
        "--ImageReader.camera_model", options.camera_model, "--SiftExtraction.use_gpu", "0",
        "--SiftExtraction.num_threads", threads, "--SiftExtraction.max_image_size",
        std::to_string(options.max_image_size), "--SiftExtraction.first_octave",
        std::to_string(octave), "--SiftExtraction.max_num_features",
        std::to_string(options.max_features)};
    if (peak_threshold > 0) {
      args.insert(args.end(), {"--SiftExtraction.peak_threshold", std::to_string(peak_threshold)});
    }
    colmap.step("feature_extractor", args);
    number_images_by_name(db);
    blank_edge_descriptors(db);
  };
  extract(database, first_octave, 0);
  const int n = static_cast<int>(image_names.size());
  // COLMAP's pair list is a name and a name per line, split at spaces; its own sequential
  // matcher (no wrap-around) serves names it could not read back.
  const bool listable = std::none_of(image_names.begin(), image_names.end(), [](const std::string& name) {
    return name.find_first_of(" \t\r\n") != std::string::npos;
  });
  // COLMAP's sequential matcher pairs each image with the next `neighbours`, without wrapping.
  const auto pairs = neighbour_pairs(n, options.neighbours, listable && options.wrap && !sweep);
  // Our exact matcher (sift_matching.h: the same matches every run), COLMAP's geometric
  // verification; with a `guide` (a database already matched and verified), guided by its
  // verified geometry, as COLMAP's guided matching does. Names with spaces cannot go in COLMAP's
  // match list: COLMAP's own (randomised) matchers take those, guided by their own verification.
  auto match = [&](const fs::path& db, bool all_pairs, const fs::path& guide) {
    const bool guided = !guide.empty();
    if (listable) {
      std::vector<std::pair<std::string, std::string>> named;
      if (all_pairs) {
        for (int i = 0; i < n; ++i) {
          for (int j = i + 1; j < n; ++j) named.emplace_back(image_names[i], image_names[j]);
        }
      } else {
        for (const auto& [i, j] : pairs) named.emplace_back(image_names[i], image_names[j]);
      }
      const auto raw = workspace / "raw_matches.txt";
      write_raw_matches(db, named, SiftMatchOptions{}, options.threads > 0 ? options.threads : thread_count(),
                        raw, guide);
      colmap.step("matches_importer",
                  {"--database_path", db.string(), "--match_list_path", raw.string(), "--match_type",
                   "raw", "--SiftMatching.use_gpu", "0",
                   // One verification thread: its RANSAC then draws for the pairs in list order.
                   "--SiftMatching.num_threads", "1"});
      return;
    }
    std::vector<std::string> args = {"--database_path", db.string(), "--SiftMatching.use_gpu", "0",
                                     "--SiftMatching.num_threads", threads};
    if (guided) args.insert(args.end(), {"--SiftMatching.guided_matching", "1"});
    if (all_pairs) {
      colmap.step("exhaustive_matcher", args);
    } else {
      args.insert(args.end(), {"--SequentialMatching.overlap", std::to_string(options.neighbours),
                               "--SequentialMatching.quadratic_overlap", "0"});
      colmap.step("sequential_matcher", args);
    }
  };
  auto map = [&](const fs::path& db, const fs::path& models, const ColmapRetry* looser) {
    fs::create_directories(models);
    std::vector<std::string> args = {"--database_path", db.string(), "--image_path",
                                     image_folder.string(), "--output_path", models.string(),
                                     "--Mapper.num_threads", threads,
                                     // Ceres sums a multi-threaded bundle adjustment's terms in
                                     // the order its threads happen to take them: the same
                                     // matches gave models differing in the last bits, under load.
                                     "--Mapper.ba_min_num_residuals_for_multi_threading",
                                     "2000000000"};
    if (looser) {
      args.insert(args.end(), {"--Mapper.abs_pose_min_num_inliers", std::to_string(looser->min_inliers),
                               "--Mapper.abs_pose_min_inlier_ratio",
                               std::to_string(looser->min_inlier_ratio)});
    }
    colmap.step("mapper", args, true);
  };
  // The matchers skip pairs a database already holds, so the retry starts from a copy taken
  // before matching.
  fs::copy_file(database, features, fs::copy_options::overwrite_existing);
  const bool all_first = options.matcher == ColmapMatcher::kExhaustive;
  match(database, all_first, {});
  map(database, sparse, nullptr);

  SfmResult result;
  std::optional<Error> broken;
  std::optional<CameraJump> fold;
  result.total = static_cast<int>(image_names.size());
  auto keep_largest = [&](const fs::path& models) {
    for (const auto& entry : fs::directory_iterator(models)) {
      // A mapper that built nothing may leave an empty model folder.
      if (!entry.is_directory() || (!fs::exists(entry.path() / "images.bin") &&
                                    !fs::exists(entry.path() / "images.txt"))) {
        continue;
      }
      // A model COLMAP left half written (a crash or a full disk after its last log line) is
      // passed over for the others, and named if nothing else registered.
      ColmapModel model;
      try {
        model = read_colmap_model(entry.path());
      } catch (const Error& e) {
        log_warning("COLMAP's model is incomplete, passed over: " + std::string(e.what()));
        if (!broken) broken = e;
        continue;
      }
      if (static_cast<int>(model.images.size()) <= result.registered) continue;
      if (sweep) {
        if (const auto jump = sweep_jump(model, image_names, sweep_times, options.fold_ratio,
                                         options.fold_min_turn_deg_s)) {
          log_warning("COLMAP's model of " + std::to_string(model.images.size()) +
                      " frames is folded (" + describe_jump(*jump) + "), passed over");
          ++result.folded;
          if (!fold) fold = jump;
          continue;
        }
      }
      result.registered = static_cast<int>(model.images.size());
      result.model = std::move(model);
      result.model_folder = entry.path();
    }
  };
  keep_largest(sparse);
  result.first_registered = result.registered;
  result.matched_pairs = all_first ? n * (n - 1) / 2 : static_cast<int>(pairs.size());
  auto too_few = [&] { return result.registered < options.retry_below * result.total; };
  // The last resorts map with the loosest of the retries' thresholds.
  const ColmapRetry* loosest = options.retries.empty() ? nullptr : &options.retries.back();
  auto report = [&](const std::string& next) {
    log_warning("COLMAP registered " + std::to_string(result.registered) + " of " +
                std::to_string(result.total) + " images; " + next);
  };
  // Looser thresholds on the matches there are cost a mapping each; matching again costs more,
  // so it comes after them.
  for (std::size_t k = 0; k < options.retries.size() && too_few(); ++k) {
    report("mapping again with looser registration (" + std::to_string(options.retries[k].min_inliers) + " inliers)");
    const fs::path models = workspace / ("sparse_looser" + std::to_string(k + 1));
    map(database, models, &options.retries[k]);
    ++result.retries;
    keep_largest(models);
  }
  bool retry_database_made = false;
  auto retry_match = [&](bool all_pairs) {
    if (!retry_database_made) fs::copy_file(features, retry_database, fs::copy_options::overwrite_existing);
    retry_database_made = true;
    match(retry_database, all_pairs, database);
  };
  for (std::size_t k = 0; k < options.retries.size() && too_few(); ++k) {
    report("mapping again with looser registration (" + std::to_string(options.retries[k].min_inliers) +
           " inliers)" + (k == 0 ? " after guided matching" : ""));
    if (k == 0) retry_match(all_first);
    const fs::path models = workspace / ("sparse_retry" + std::to_string(k + 1));
    map(retry_database, models, &options.retries[k]);
    ++result.retries;
    keep_largest(models);
  }
  // Photos not taken in the order of the walk: their neighbours in file order may not overlap.
  // After the retries, as on a walk the pairs it adds see too little of each other to register a
  // view.
  if (too_few() && options.matcher == ColmapMatcher::kAuto && n <= options.exhaustive_up_to) {
    report("matching every pair of images");
    retry_match(true);
    const fs::path models = workspace / "sparse_all_pairs";
    map(retry_database, models, loosest);
    result.widened = true;
    result.matched_pairs = n * (n - 1) / 2;
    keep_largest(models);
  }
  // Last, new features: where a close photo fills the view with skin, which has little contrast,
  // SIFT finds too few features to tie that view to its neighbours. Extracted again on
  // the images doubled and with a lower contrast threshold, matched, then matched again guided by
  // that matching's geometry, and mapped with the loosest thresholds.
  if (too_few() && options.finer_peak_threshold > 0) {
    char threshold[32];
    std::snprintf(threshold, sizeof threshold, "%g", options.finer_peak_threshold);
    report(std::string("extracting finer features (images doubled, contrast threshold ") + threshold + ")");
    const auto finer = workspace / "database_finer.db";
    const auto finer_guided = workspace / "database_finer_guided.db";
    extract(finer, -1, options.finer_peak_threshold);
    fs::copy_file(finer, finer_guided);
    const bool every = all_first || result.widened;
    if (listable) match(finer, every, {});
    match(finer_guided, every, finer);
    const fs::path models = workspace / "sparse_finer";
    map(finer_guided, models, loosest);
    ++result.retries;
    result.finer = true;
    keep_largest(models);
  }
  fs::remove(features);
  if (result.registered == 0 && broken) {
    throw Error("COLMAP wrote no complete model (a crash or a full disk while writing?): " +
                    broken->what_part(),
                broken->where());
  }
  if (result.registered == 0 && fold) {
    throw Error("every model COLMAP built of the frames is folded (" + describe_jump(*fold) +
                    "): its camera poses would be wrong; film the sweep again, slower and without pauses",
                colmap.log().string());
  }
  if (result.registered == 0) {
    throw Error("COLMAP registered no images (too little texture or overlap between the photos?)",
                colmap.log().string());
  }
  return result;
}

}  // namespace hs
