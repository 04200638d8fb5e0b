// Camera poses from photos with the real COLMAP binary (Debian's 3.8, CPU, headless).
//
//   feature_extractor (one shared camera, images capped at max_image_size)
//   -> matching: each image with its `neighbours` on either side in file order, the last wrapping
//      round to the first (`wrap`: a capture is a walk around the hand; a full circle closes), or
//      every pair (kExhaustive), by our exact matcher (sift_matching.h: the same matches on every
//      run, so the same photos give the same poses) and COLMAP's geometric verification
//      (matches_importer, raw); image names with spaces fall back to COLMAP's own matchers
//   -> mapper -> the model with the most registered images
//   -> while the largest model registers fewer than `retry_below` of the images: mapped again
//      with looser absolute-pose thresholds, each of `retries` in turn; then the same features
//      matched again guided by the first matching's verified geometry (more inliers on wide
//      baselines, once) and mapped with each of `retries` again
//   -> kAuto, when still too few: every pair matched (as the retry) and mapped with the loosest
//      thresholds, for photos whose file order is not the order they were taken in
//   -> when still too few: features extracted again, finer (`finer_peak_threshold`), matched
//      (every pair if every pair was), matched again guided, mapped with the loosest thresholds
//   the largest of all the models is kept.
//
// A retry costs a matching and a mapping, so it runs only on captures that need it: at the ends
// of a hand-held arc the views are grazing and far apart, and COLMAP's default thresholds (30
// inliers, 25%) drop them although 10-20 correct inliers exist (BENCHMARKS.md, accuracy: the
// registered views' poses stay within a few mm and about a degree of the truth).
//
// Undistortion to PINHOLE happens in HandSplatter (core/camera.h undistort_image), the same way
// for COLMAP's poses and for poses a user brings: COLMAP's image_undistorter would also crop.
//
// Everything COLMAP writes goes under `workspace`; the image folder is only read. COLMAP's
// output is appended to workspace/colmap.log, whose tail is quoted when a step fails.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>
#include <string>
#include <vector>

#include "handsplatter/core/describe.h"
#include "handsplatter/io/colmap_model.h"

namespace hs {

// kAuto: neighbours, every pair as a last resort; kSequential: neighbours only.
enum class ColmapMatcher { kAuto, kExhaustive, kSequential };
std::string_view colmap_matcher_name(ColmapMatcher matcher);  // "auto", "exhaustive", "sequential"
std::optional<ColmapMatcher> colmap_matcher_from_name(std::string_view name);
HS_DESCRIBE_ENUM(ColmapMatcher, colmap_matcher_name, colmap_matcher_from_name)

// One looser mapping: Mapper.abs_pose_min_num_inliers and abs_pose_min_inlier_ratio (COLMAP's
// defaults 30 and 0.25).
struct ColmapRetry {
  int min_inliers = 15;
  double min_inlier_ratio = 0.15;
};
HS_DESCRIBE(ColmapRetry, min_inliers, min_inlier_ratio)

struct ColmapOptions {
  std::string binary = "colmap";
  ColmapMatcher matcher = ColmapMatcher::kAuto;
  int neighbours = 5;                 // matched on either side of an image in file order
  // The last images matched with the first too: photos of a walk round the hand may close the
  // circle, and their file order need not start at an end. Never for a sweep (run_colmap).
  bool wrap = true;
  // A sweep's model whose view turns faster between two neighbouring frames than `fold_ratio`
  // times the sweep's median and `fold_min_turn_deg_s` (sweep_jump) is folded and passed over:
  // a fold turns the views of half the sweep at once, several times faster than a hand-held
  // sweep turns anywhere (BENCHMARKS.md, video); the floor keeps a slow sweep's small median
  // from making ordinary sway a jump.
  double fold_ratio = 4;
  double fold_min_turn_deg_s = 20;
  int exhaustive_up_to = 60;          // kAuto: every pair only for at most this many images
  int max_image_size = 1600;          // SIFT on images capped at this many pixels per side
  // SIFT on the images doubled (SiftExtraction.first_octave -1, COLMAP's default) only when
  // their long side, after max_image_size, is under this: 640 px photos at their own size give
  // too few features to register (colmap_runner_test), while above it doubling costs about four
  // times the extraction for no more registered views (BENCHMARKS.md, measure). 0: never.
  int upsample_below = 800;
  // COLMAP's own default is 8192; exhaustive matching costs grow with its square, and 2048 still
  // registered every view of the synthetic captures (BENCHMARKS.md, measure).
  int max_features = 2048;
  std::string camera_model = "SIMPLE_RADIAL";
  int threads = -1;                   // -1: COLMAP's default (all cores)
  // A step of a 15-30 photo capture takes minutes; one still running after an hour has hung
  // (the error says so and quotes its log) instead of holding the run forever.
  double step_timeout_s = 3600;
  double retry_below = 0.9;           // registered fraction that triggers a retry; 0: never
  std::vector<ColmapRetry> retries = {{15, 0.15}, {10, 0.10}};
  // The last retry's SIFT contrast threshold (SiftExtraction.peak_threshold; COLMAP's default is
  // 0.02 / 3 octave levels = 0.0067), on the images doubled: at the default a close photo that
  // the palm fills gives too few features to tie it to its neighbours (BENCHMARKS.md,
  // accuracy). 0: no such retry.
  double finer_peak_threshold = 0.002;
  void check() const;
};
HS_DESCRIBE(ColmapOptions, binary, matcher, neighbours, wrap, fold_ratio, fold_min_turn_deg_s, exhaustive_up_to, max_image_size, upsample_below, max_features, camera_model, threads, step_timeout_s, retry_below, retries, finer_peak_threshold)

struct SfmResult {
  ColmapModel model;                    // the largest model, in the original images' pixels
  std::filesystem::path model_folder;   // where it is (sparse/N)
  int registered = 0;
  int total = 0;
  int retries = 0;            // looser mappings that ran (a model is kept only when larger)
  int first_registered = 0;   // what the first mapping registered
  int matched_pairs = 0;      // image pairs matched (every pair once `widened`)
  bool widened = false;       // kAuto matched every pair after the neighbours and retries registered too few
  bool finer = false;         // features were extracted again, finer, after every other retry
  int folded = 0;             // a sweep's models passed over as folded (sweep_jump)
};

// The image pairs (i < j, indices into the images in file order) each within `neighbours` of
// the other, around the circle of `n` when `wrap`: every pair once, all of them when
// 2 * neighbours >= n - 1 (wrapping) or neighbours >= n - 1.
std::vector<std::pair<int, int>> neighbour_pairs(int n, int neighbours, bool wrap = true);

// Where a sweep's view jumps: the registered images taken in the order of `image_names` (taken
// at `times`, seconds, one per name), each neighbouring two's turn (the angle between their
// viewing directions: a roll about the view is no jump) per second between them; the first such
// turn over `ratio` times the median of them all and over `min_turn_deg_s`. nullopt when there
// is none or fewer than three of the names are registered.
struct CameraJump {
  std::string from, to;  // image names
  double turn_deg_s = 0;
  double median_deg_s = 0;
};
std::optional<CameraJump> sweep_jump(const ColmapModel& model, const std::vector<std::string>& image_names,
                                     const std::vector<double>& times, double ratio,
                                     double min_turn_deg_s);

// `image_names` are file names inside `image_folder`. `sweep_times`, when given (one per name,
// seconds), says the images are the frames of one sweep in that order (a video's): its ends
// (palmar and dorsal on a 180 degree arc) see nothing in common, so the neighbour pairs do not
// wrap round (that only offers the mapper wrong pairs to fold the model on; the every-pair and
// finer retries, last resorts, do match them), and a folded model is passed over (`fold_ratio`). Throws hs::Error when COLMAP is missing, a step fails or runs past
// `step_timeout_s`, or no model is produced (naming the jump when every model of a sweep was
// folded).
SfmResult run_colmap(const std::filesystem::path& image_folder,
                     const std::vector<std::string>& image_names,
                     const std::filesystem::path& workspace, const ColmapOptions& options,
                     const std::vector<double>& sweep_times = {});

}  // namespace hs
