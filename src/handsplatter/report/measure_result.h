// result.json, typed. Written once, by `measure` (pipeline/measure.h run_measure); read by
// report.html, the CLI's angle table and the commands that re-score a finished workspace, all
// through read_measure_result: a file of another format version, or one with a missing or
// mistyped field (an older HandSplatter's, a hand-edited one), is refused with the file and the
// field named, never half-read.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "handsplatter/core/describe.h"
#include "handsplatter/video/frames.h"

namespace hs {

// Bumped whenever a field changes meaning, is added or removed.
inline constexpr int kMeasureResultFormat = 3;

// One joint's row of angles.csv (the default method).
struct ResultAngle {
  std::string finger{}, joint{};                  // goniometry's names
  std::optional<double> angle_deg{};              // empty when failed
  std::optional<double> ci95_low{}, ci95_high{};  // the hand fit's 95% interval, when it gives one
  // Its two parts (SDs, degrees): the views' scatter, the landmark error they all share.
  std::optional<double> sd_views_deg{}, sd_shared_deg{};
  std::string method{};
  int views = 0;       // fewest views behind any point the angle uses
  std::string qc{};    // "ok", "wide" or "failed" (handfit::Verdict)
  std::string why{};   // why wide or failed; empty when ok
};
HS_DESCRIBE(ResultAngle, finger, joint, angle_deg, ci95_low, ci95_high, sd_views_deg, sd_shared_deg,
            method, views, qc, why)

// One of the 21 hand points of one method.
struct ResultPoint {
  bool excluded = true;
  std::string qc{};
  std::vector<int> views_used{};  // the views (indices into MeasureResult::views) behind the point
  std::optional<double> reprojection_px{};  // empty when not triangulated
  double mask_agreement = 0;
  int hill_climb_steps = 0;
  std::optional<std::array<double, 3>> position{};      // after refinement; empty when not triangulated
  std::optional<std::array<double, 3>> triangulated{};  // before it
};
HS_DESCRIBE(ResultPoint, excluded, qc, views_used, reprojection_px, mask_agreement, hill_climb_steps,
            position, triangulated)

struct ResultView {
  std::string name;
  std::string landmarks;  // pipeline/view_landmarks.h landmark_source_name
  bool mask = false;
};
HS_DESCRIBE(ResultView, name, landmarks, mask)

// The hand cloud's frame: centroid, long axis, length (world units).
struct ResultHandFrame {
  std::array<double, 3> centroid{}, axis{};
  double length = 0;
};
HS_DESCRIBE(ResultHandFrame, centroid, axis, length)

// Whether the capture can be trusted at all, checked before any angle: how the registered
// cameras spread round the hand (reconstruct/capture_spread.h) and in how many views the palm
// detector itself found the hand. `problems`: each in words a user can act on; empty when none.
struct ResultCapture {
  int views = 0;          // registered
  int positions = 0;      // distinct camera positions among them
  double arc_deg = 0;     // the widest angle between two of them, seen from the hand
  int detected = 0;       // views in which the palm detector found the hand
  std::vector<std::string> problems{};
};
HS_DESCRIBE(ResultCapture, views, positions, arc_deg, detected, problems)

struct MeasureResult {
  int format = kMeasureResultFormat;
  std::string subject;
  std::string hand;         // "left" or "right"
  std::string hand_source;  // "option" or "mediapipe"
  std::string default_method;
  std::vector<ResultAngle> angles;
  std::map<std::string, std::vector<ResultPoint>> points;  // "triangulation+refinement" -> 21
  std::vector<ResultView> views;                            // the registered views
  std::string results_key;
  std::optional<ResultHandFrame> hand_frame;  // when the hand cloud was made
  std::string photos;                         // the photo folder or the video, absolute
  std::vector<std::string> skipped_photos;    // "<file>: <why>"
  std::optional<TakenFrames> video;           // when the input was a video
  ResultCapture capture;
  // Each stage's own summary as its folder records it (e.g. poses: source, registered, total);
  // their fields differ by stage and by where the data came from.
  nlohmann::json stages = nlohmann::json::object();
  std::map<std::string, double> timings_s;
  std::map<std::string, bool> stages_reused;
  nlohmann::json options = nlohmann::json::object();  // MeasureOptions as the run used them

  // The points of the default method (its "triangulation+refinement"), or null.
  const std::vector<ResultPoint>* default_points() const;
  // When no joint has an angle: why, the capture's problems first, else the rows' first reason.
  std::optional<std::string> nothing_measured() const;
};
HS_DESCRIBE(MeasureResult, format, subject, hand, hand_source, default_method, angles, points, views,
            results_key, hand_frame, photos, skipped_photos, video, capture, stages, timings_s,
            stages_reused, options)

std::string measure_result_text(const MeasureResult& result);  // result.json's content
MeasureResult parse_measure_result(const std::string& text, const std::string& where);
MeasureResult read_measure_result(const std::filesystem::path& file);

}  // namespace hs
