#include "handsplatter/report/measure_report.h"

#include <gtest/gtest.h>

#include "handsplatter/video/frames.h"

namespace hs {
namespace {

using nlohmann::json;

MeasureResult example_result() {
  MeasureResult r;
  r.subject = "<script>alert(1)</script>";
  r.hand = "left";
  r.hand_source = "option";
  r.default_method = "robust+none+anatomical";
  r.angles = {{.finger = "index", .joint = "PIP", .angle_deg = 23.456, .views = 16, .qc = "ok"},
              {.finger = "small", .joint = "DIP", .views = 3, .qc = "failed", .why = "seen in 3 of 24 views"}};
  r.stages = {{"poses", {{"source", "colmap"}, {"registered", 22}, {"total", 24}}}};
  r.skipped_photos = {"notes.txt: not an image file"};
  r.timings_s = {{"poses", 61.2}, {"splats", 40.0}, {"cloud", 2.0}};
  r.stages_reused = {{"poses", true}, {"splats", false}};
  r.options = {{"max_size", 1280}};
  return r;
}

TEST(MeasureReport, AWideReadingIsGreyWithItsValueIntervalAndReason) {
  MeasureResult r = example_result();
  r.angles.push_back({.finger = "middle", .joint = "PIP", .angle_deg = 71.24, .ci95_low = 52.0,
                      .ci95_high = 90.5, .views = 20, .qc = "wide",
                      .why = "95% interval of 38.5 deg is wider than 15.0 deg"});
  const std::string html = measure_report_html(r, {});
  EXPECT_NE(html.find("2 of 3 joints measured, 1 of them precisely enough"), std::string::npos);
  const auto row = html.find("<tr class=\"wide\"><td>middle</td><td>PIP</td>");
  ASSERT_NE(row, std::string::npos);
  const std::string line = html.substr(row, html.find("</tr>", row) - row);
  EXPECT_NE(line.find("71.2&deg;"), std::string::npos) << line;
  EXPECT_NE(line.find("52.0 to 90.5&deg;"), std::string::npos) << line;
  EXPECT_NE(line.find("wide: 95% interval of 38.5 deg"), std::string::npos) << line;
  EXPECT_NE(html.find("tr.wide td { color: #888; }"), std::string::npos);
}

TEST(MeasureReport, ListsAnglesAndGivesTheReasonForAnExcludedJoint) {
  const std::string html = measure_report_html(example_result(), {});
  EXPECT_NE(html.find("1 of 2 joints measured"), std::string::npos);
  EXPECT_NE(html.find("23.5&deg;"), std::string::npos);
  EXPECT_NE(html.find("not measured"), std::string::npos);
  EXPECT_NE(html.find("seen in 3 of 24 views"), std::string::npos);
  EXPECT_NE(html.find("signed flexion"), std::string::npos);
  EXPECT_NE(html.find("22 of 24 photos registered"), std::string::npos);
  EXPECT_NE(html.find("notes.txt: not an image file"), std::string::npos);
  EXPECT_NE(html.find("reused from an earlier run"), std::string::npos);
  EXPECT_NE(html.find("103.2"), std::string::npos) << "total of the stage times";
  EXPECT_LT(html.find("<td>splats"), html.find("<td>cloud")) << "stages in the pipeline's order";
}

TEST(MeasureReport, ShowsTheIntervalsOnlyWhenTheMethodGivesThem) {
  MeasureResult result = example_result();
  EXPECT_EQ(measure_report_html(result, {}).find("95% interval"), std::string::npos);
  result.angles[0].ci95_low = 20.04;
  result.angles[0].ci95_high = 26.96;
  const std::string html = measure_report_html(result, {});
  EXPECT_NE(html.find("<th>95% interval</th>"), std::string::npos);
  EXPECT_NE(html.find("20.0 to 27.0&deg;"), std::string::npos);
  EXPECT_NE(html.find("the error they all share"), std::string::npos) << "what the interval holds";
}

TEST(MeasureReport, TheCapturesProblemsComeBeforeAnyAngle) {
  MeasureResult result = example_result();
  result.capture = {.views = 22, .positions = 18, .arc_deg = 171.4, .detected = 20, .problems = {}};
  std::string html = measure_report_html(result, {});
  EXPECT_EQ(html.find("capture-problems\">"), std::string::npos) << "nothing wrong, no box";
  EXPECT_NE(html.find("from 18 camera positions spanning 171 degrees"), std::string::npos);
  result.capture.detected = 2;
  result.capture.problems = {"the palm detector found the hand in only 2 of the 22 views <&>"};
  html = measure_report_html(result, {});
  const auto box = html.find("class=\"capture-problems\"");
  ASSERT_NE(box, std::string::npos);
  EXPECT_NE(html.find("only 2 of the 22 views &lt;&amp;&gt;"), std::string::npos);
  EXPECT_LT(box, html.find("1 of 2 joints measured"));
}

TEST(MeasureReport, EscapesWhatCameFromTheUser) {
  const std::string html = measure_report_html(example_result(), {});
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
}

TEST(MeasureReport, EmbedsFigures) {
  ReportFigure figure{"view_000.png", "palmar", cv::Mat(20, 30, CV_8UC3, cv::Scalar(9, 9, 9))};
  const std::string html = measure_report_html(example_result(), {figure});
  EXPECT_NE(html.find("src=\"data:image/jpeg;base64,/9j/"), std::string::npos);
  EXPECT_NE(html.find("palmar"), std::string::npos);
}

TEST(MeasureReport, AnEmptyResultGivesAPageWithoutGuesses) {
  const std::string html = measure_report_html(MeasureResult{}, {});
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_NE(html.find("0 of 0 joints measured"), std::string::npos);
  EXPECT_EQ(html.find("registered"), std::string::npos) << "no poses summary, no poses line";
}

TEST(MeasureReport, AVideoShowsTheFramesTakenOnItsTimeline) {
  MeasureResult result = example_result();
  result.photos = "/clinic/<hand>.mp4";
  TakenFrames v;
  v.total_frames = 300;
  v.fps = 30;
  v.duration_s = 10;
  v.rotation_deg = 90;
  v.hand_absent = {{4.0, 5.0}};
  v.frames = {{12, 0.4, 0.21, "frame_00012.png"}, {250, 8.33, 0.3, "frame_00250.png"}};
  result.video = v;
  const std::string html = measure_report_html(result, {});
  EXPECT_NE(html.find("300 frames at 30.0 frames a second, turned 90&deg; by its tag; 2 frames taken"),
            std::string::npos);
  EXPECT_NE(html.find("/clinic/&lt;hand&gt;.mp4"), std::string::npos);
  EXPECT_EQ(html.find("<hand>"), std::string::npos);
  EXPECT_NE(html.find("x1=\"533.1\""), std::string::npos) << "frame 250 at 8.33 of 10 s on 640 px";
  EXPECT_NE(html.find("<title>no hand 4.0-5.0 s</title>"), std::string::npos);
  EXPECT_NE(html.find("<td>frame_00250.png</td>"), std::string::npos);
  EXPECT_NE(html.find("22 of 24 frames registered"), std::string::npos);
}

}  // namespace
}  // namespace hs
