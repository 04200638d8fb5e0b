#include "handsplatter/report/measure_report.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <sstream>
#include <vector>

#include "handsplatter/report/hand_view.h"
#include "handsplatter/report/html.h"
#include "handsplatter/video/frames.h"

namespace hs {
namespace {

using nlohmann::json;

constexpr const char* kStyle = R"(
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 60em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.5em 0; }
th, td { border-bottom: 1px solid #ccc; padding: 0.25em 0.8em; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.excluded td { color: #a00; }
tr.wide td { color: #888; }
.note { color: #555; font-size: 0.9em; }
.capture-problems { border: 2px solid #a00; background: #fff4f4; padding: 0.4em 1em; }
figure { display: inline-block; margin: 0.5em; vertical-align: top; max-width: 28em; }
figure img { max-width: 100%; border: 1px solid #ccc; }
pre { background: #f5f5f5; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
.hand3d { position: relative; width: 100%; height: 30em; border: 1px solid #ccc; overflow: hidden; }
.hand3d canvas { width: 100%; height: 100%; display: block; cursor: grab; touch-action: none; }
.hand3d-label { position: absolute; font-size: 0.8em; background: rgba(255,255,255,0.85);
  padding: 0 0.25em; border-radius: 3px; pointer-events: none; white-space: nowrap; }
.hand3d-label.excluded { color: #a00; }
.hand3d-leader { position: absolute; height: 0; border-top: 1px solid #999; transform-origin: 0 0;
  pointer-events: none; }
.hand3d-toggle { position: absolute; top: 0.5em; right: 0.7em; font-size: 0.85em; background: #fff; }
)";

std::string text_of(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) return "";
  const json& v = j[key];
  return v.is_string() ? v.get<std::string>() : v.dump();
}

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string definition_sentence(const std::string& method) {
  if (method.ends_with("+anatomical")) {
    return "Angles are signed flexion (neutral-zero method): 0&deg; is straight, flexion is "
           "positive, hyperextension negative; finger MCPs are measured against the palm.";
  }
  if (method.ends_with("+paper")) {
    return "Angles are the unsigned angle between consecutive bones (0&deg; straight), as in the "
           "HandSplatter paper; hyperextension reads as positive.";
  }
  return "";
}

void angles_section(std::ostringstream& out, const MeasureResult& result) {
  out << "<h2>Joint angles</h2>\n";
  const std::string& method = result.default_method;
  if (!method.empty()) {
    out << "<p>Method <code>" << html_escape(method) << "</code>. " << definition_sentence(method)
        << " The other methods this run could compute are in <code>angles_all.csv</code> (those that read the splat cloud only when it was made).</p>\n";
  }
  int measured = 0, ok = 0;
  bool intervals = false;
  for (const ResultAngle& row : result.angles) intervals = intervals || row.ci95_low.has_value();
  std::ostringstream rows;
  for (const ResultAngle& row : result.angles) {
    if (row.angle_deg) ++measured;
    if (row.angle_deg && row.qc == "ok") ++ok;
    const char* row_class = !row.angle_deg ? " class=\"excluded\"" : row.qc == "wide" ? " class=\"wide\"" : "";
    rows << "<tr" << row_class << "><td>"
         << html_escape(row.finger) << "</td><td>" << html_escape(row.joint)
         << "</td><td class=\"num\">"
         << (row.angle_deg ? fixed(*row.angle_deg, 1) + "&deg;" : "not measured");
    if (intervals) {
      rows << "</td><td class=\"num\">"
           << (row.ci95_low && row.ci95_high
                   ? fixed(*row.ci95_low, 1) + " to " + fixed(*row.ci95_high, 1) + "&deg;"
                   : "");
    }
    rows << "</td><td class=\"num\">" << row.views << "</td><td>" << html_escape(row.qc)
         << (row.why.empty() ? "" : ": " + html_escape(row.why)) << "</td></tr>\n";
  }
  const int total = static_cast<int>(result.angles.size());
  out << "<p><b>" << measured << " of " << total << " joints measured, " << ok
      << " of them precisely enough for a clinical decision (ok).</b>"
      << (measured > ok ? " A <span style=\"color:#888\">grey</span> (wide) reading has a value and its "
                          "interval, but the interval is wider than a second examiner's "
                          "goniometer would add: read it as a range, not a number."
                        : "")
      << (measured < total ? " A joint that failed has no angle and the reason instead: no number "
                             "is better than a wrong one."
                           : "")
      << (intervals ? " The interval is the hand fit's 95% interval for the angle: the spread of "
                      "the views' landmarks and the error they all share (MediaPipe's points are "
                      "not joint centres, least so on a curled finger)."
                    : "")
      << "</p>\n<table>\n<tr><th>finger</th><th>joint</th><th>angle</th>"
      << (intervals ? "<th>95% interval</th>" : "")
      << "<th>views</th><th>quality control</th></tr>\n"
      << rows.str() << "</table>\n";
}

// Which frames of the video were measured, on its timeline: a tick per frame taken, red where
// the hand was out of view.
void video_section(std::ostringstream& out, const MeasureResult& result) {
  if (!result.video) return;
  const TakenFrames& v = *result.video;
  out << "<h2>The video</h2>\n<p>" << html_escape(result.photos) << ": "
      << fixed(v.duration_s, 1) << " s, " << v.total_frames << " frames at " << fixed(v.fps, 1)
      << " frames a second" << (v.rotation_deg ? ", turned " + std::to_string(v.rotation_deg) + "&deg; by its tag" : "")
      << "; " << v.frames.size() << " frames taken, spread over the sweep, each the sharpest of "
      << "its stretch with the hand in view (blur 0 sharp .. 1; the hand's median over the video "
      << fixed(v.median_blur, 2) << ").</p>\n";
  constexpr double kWidth = 640, kHeight = 40;
  const double span = std::max(v.duration_s, 1e-6);
  out << "<svg width=\"" << kWidth << "\" height=\"" << kHeight + 16
      << "\" role=\"img\" aria-label=\"timeline of the frames taken\">\n"
      << "<rect x=\"0\" y=\"10\" width=\"" << kWidth << "\" height=\"" << kHeight - 20
      << "\" fill=\"#eee\"/>\n";
  for (const auto& [from, to] : v.hand_absent) {
    out << "<rect x=\"" << fixed(kWidth * from / span, 1) << "\" y=\"10\" width=\""
        << fixed(kWidth * (to - from) / span, 1) << "\" height=\"" << kHeight - 20
        << "\" fill=\"#e66\"><title>no hand " << fixed(from, 1) << "-" << fixed(to, 1) << " s</title></rect>\n";
  }
  for (const TakenFrame& f : v.frames) {
    const double x = kWidth * f.time_s / span;
    out << "<line x1=\"" << fixed(x, 1) << "\" x2=\"" << fixed(x, 1) << "\" y1=\"4\" y2=\""
        << kHeight - 4 << "\" stroke=\"#06c\" stroke-width=\"2\"><title>" << html_escape(f.name) << ", "
        << fixed(f.time_s, 2) << " s, blur " << fixed(f.blur, 2) << "</title></line>\n";
  }
  out << "<text x=\"0\" y=\"" << kHeight + 12 << "\" font-size=\"11\">0 s</text><text x=\""
      << kWidth - 40 << "\" y=\"" << kHeight + 12 << "\" font-size=\"11\">" << fixed(v.duration_s, 1)
      << " s</text>\n</svg>\n";
  if (!v.hand_absent.empty()) {
    out << "<p class=\"note\">Red: stretches in which the hand was not found; a frame taken there serves the camera poses, its hand is recovered from the neighbouring views.</p>\n";
  }
  out << "<details><summary>The " << v.frames.size() << " frames taken</summary>\n<table>\n"
      << "<tr><th>frame</th><th>time (s)</th><th>blur</th></tr>\n";
  for (const TakenFrame& f : v.frames) {
    out << "<tr><td>" << html_escape(f.name) << "</td><td class=\"num\">" << fixed(f.time_s, 2)
        << "</td><td class=\"num\">" << fixed(f.blur, 2) << "</td></tr>\n";
  }
  out << "</table>\n</details>\n";
}

// Above the angles, so that no number is read before what is wrong with the photos.
void capture_section(std::ostringstream& out, const MeasureResult& result) {
  if (result.capture.problems.empty()) return;
  out << "<div class=\"capture-problems\"><p><strong>The photos cannot be trusted as they are:"
         "</strong></p>\n<ul>\n";
  for (const std::string& p : result.capture.problems) out << "<li>" << html_escape(p) << "</li>\n";
  out << "</ul></div>\n";
}

void views_section(std::ostringstream& out, const MeasureResult& result) {
  const bool video = result.video.has_value();
  out << "<h2>" << (video ? "Frames and views" : "Photos and views") << "</h2>\n<ul>\n";
  const json& stages = result.stages;
  if (stages.contains("poses")) {
    const json& p = stages["poses"];
    out << "<li>Camera poses (" << html_escape(text_of(p, "source")) << "): "
        << html_escape(text_of(p, "registered")) << " of " << html_escape(text_of(p, "total"))
        << (video ? " frames" : " photos") << " registered, from " << result.capture.positions
        << " camera positions spanning " << static_cast<int>(std::lround(result.capture.arc_deg))
        << " degrees round the hand.</li>\n";
  }
  if (stages.contains("landmarks")) {
    const json& l = stages["landmarks"];
    out << "<li>Hand landmarks: found by MediaPipe in " << html_escape(text_of(l, "detected"))
        << " of " << html_escape(text_of(l, "views")) << " views, recovered in "
        << html_escape(text_of(l, "recovered_from_neighbours")) << " from neighbouring views and "
        << html_escape(text_of(l, "recovered_from_projection"))
        << " from the other views' hand.</li>\n";
  }
  if (stages.contains("masks")) {
    const json& m = stages["masks"];
    out << "<li>Hand masks: " << html_escape(text_of(m, "views_with_mask")) << " of "
        << html_escape(text_of(m, "views")) << " views.</li>\n";
  }
  if (stages.contains("cloud")) {
    const json& c = stages["cloud"];
    if (c.is_object() && c.contains("skipped")) {
      out << "<li>Gaussian splats and hand point cloud: not made (" << html_escape(text_of(c, "skipped"))
          << ").</li>\n";
    } else {
      out << "<li>Hand point cloud: " << html_escape(text_of(c, "points")) << " of "
          << html_escape(text_of(c, "splats")) << " Gaussian splats inside the masks.</li>\n";
    }
  }
  out << "</ul>\n";
  if (!result.skipped_photos.empty()) {
    out << "<p>Files skipped in the photo folder:</p>\n<ul>\n";
    for (const std::string& s : result.skipped_photos) out << "<li>" << html_escape(s) << "</li>\n";
    out << "</ul>\n";
  }
}

void figures_section(std::ostringstream& out, const std::vector<ReportFigure>& figures) {
  if (figures.empty()) return;
  out << "<h2>The measurement on the photos</h2>\n<p class=\"note\">Cyan: the hand mask's "
         "outline. Yellow: MediaPipe's landmarks in that photo. Green: the measured points, "
         "projected back; red crosses: points that failed quality control (an angle can also "
         "be excluded for itself, as the table says).</p>\n";
  for (const auto& f : figures) {
    out << "<figure><img alt=\"" << html_escape(f.title) << "\" src=\"" << jpeg_data_uri(f.image_rgb)
        << "\"><figcaption><b>" << html_escape(f.title) << "</b> " << html_escape(f.caption)
        << "</figcaption></figure>\n";
  }
}

void run_section(std::ostringstream& out, const MeasureResult& result) {
  out << "<h2>How this was measured</h2>\n";
  if (!result.photos.empty()) {
    out << "<p>" << (result.video ? "Video" : "Photos") << ": <code>" << html_escape(result.photos)
        << "</code>.</p>\n";
  }
  if (!result.timings_s.empty()) {
    double total = 0;
    out << "<table>\n<tr><th>stage</th><th>seconds</th><th></th></tr>\n";
    std::vector<std::string> order = {"images", "poses", "landmarks", "masks",
                                      "splats", "cloud", "joints_and_angles"};
    for (const auto& [stage, seconds] : result.timings_s) {
      if (std::find(order.begin(), order.end(), stage) == order.end()) order.push_back(stage);
    }
    for (const std::string& stage : order) {
      const auto seconds = result.timings_s.find(stage);
      if (seconds == result.timings_s.end()) continue;
      total += seconds->second;
      const auto reused = result.stages_reused.find(stage);
      const bool was_reused = reused != result.stages_reused.end() && reused->second;
      out << "<tr><td>" << html_escape(stage) << "</td><td class=\"num\">"
          << fixed(seconds->second, 1) << "</td><td>"
          << (was_reused ? "reused from an earlier run" : "") << "</td></tr>\n";
    }
    out << "<tr><td><b>total</b></td><td class=\"num\"><b>" << fixed(total, 1)
        << "</b></td><td></td></tr>\n</table>\n";
  }
  out << "<details><summary>Every parameter</summary><pre>"
      << html_escape(result.options.dump(2)) << "</pre></details>\n";
}

}  // namespace

std::string measure_report_html(const MeasureResult& result, const std::vector<ReportFigure>& figures,
                                const ReportCloud& cloud) {
  const std::string& subject = result.subject;
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << "HandSplatter: " << html_escape(subject) << "</title>\n<style>" << kStyle
      << "</style>\n</head>\n<body>\n<h1>HandSplatter measurement: " << html_escape(subject)
      << "</h1>\n";
  if (!result.hand.empty()) {
    out << "<p>" << html_escape(result.hand) << " hand"
        << (result.hand_source == "mediapipe" ? " (as MediaPipe saw it)" : "") << ".</p>\n";
  }
  capture_section(out, result);
  angles_section(out, result);
  out << hand_view_section(result, cloud);
  figures_section(out, figures);
  video_section(out, result);
  views_section(out, result);
  run_section(out, result);
  out << "<p class=\"note\">Made by HandSplatter from photos alone. A research tool: check the "
         "pictures above before relying on a number.</p>\n</body>\n</html>\n";
  return out.str();
}

}  // namespace hs
