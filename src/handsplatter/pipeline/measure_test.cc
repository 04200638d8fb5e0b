// `measure` end to end on a rendered capture with its true cameras (COLMAP itself is tested in
// sfm/colmap_runner_test): landmarks, masks, splats, carving, joints, angles, and the workspace's
// resumption.
#include "handsplatter/pipeline/measure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <array>
#include <fstream>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/pipeline/measure_testing.h"
#include "handsplatter/pipeline/view_landmarks.h"
#include "handsplatter/synth/test_capture.h"

namespace hs {
namespace {

const std::filesystem::path& capture() { return testing::shared_test_capture(); }

// With the splats, so that every stage and every method runs.
MeasureOptions quick_options() {
  MeasureOptions o;
  o.splats = true;
  o.colmap_model = capture() / "truth";
  o.max_size = 640;
  o.train.iterations = 400;
  o.train_size = 320;
  return o;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::map<std::string, std::filesystem::file_time_type> stamps(const std::filesystem::path& out) {
  std::map<std::string, std::filesystem::file_time_type> t;
  for (const char* stage : {"images", "poses", "landmarks", "masks", "splats", "cloud"}) {
    t[stage] = std::filesystem::last_write_time(out / stage / ".stage.json");
  }
  return t;
}

TEST(Measure, PhotosToAnglesWithTrueCameras) {
  const auto out = std::filesystem::temp_directory_path() / "hs_measure_test_out";
  std::filesystem::remove_all(out);
  const auto photos = capture() / "images";
  const auto photos_before = std::distance(std::filesystem::directory_iterator(photos), {});
  const MeasureResult result = run_measure(photos, out, quick_options());

  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(photos), {}), photos_before);
  for (const char* file : {"angles.csv", "angles_all.csv", "result.json", "joints.ply", "report.html"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos);
  }
  // result.json is what run_measure returned, and reads back whole.
  EXPECT_EQ(measure_result_text(read_measure_result(out / "result.json")), measure_result_text(result));
  EXPECT_EQ(result.hand, "left");  // the capture's hand, from MediaPipe's vote
  EXPECT_EQ(result.subject, capture().filename().string()) << "CAPTURE/images is CAPTURE";
  std::ifstream report_file(out / "report.html");
  const std::string report((std::istreambuf_iterator<char>(report_file)), {});
  EXPECT_NE(report.find(" of 14 joints measured"), std::string::npos);
  std::size_t figures = 0;
  for (auto at = report.find("data:image/jpeg"); at != std::string::npos;
       at = report.find("data:image/jpeg", at + 1)) {
    ++figures;
  }
  EXPECT_EQ(figures, 3u) << "the first, middle and last view with a hand";
  EXPECT_EQ(result.stages["poses"]["registered"], 24);
  // A capture walked along the arc passes its own checks, and result.json says how it spread.
  EXPECT_EQ(result.capture.views, 24);
  EXPECT_GE(result.capture.positions, 20);
  EXPECT_GT(result.capture.arc_deg, 120);
  EXPECT_GE(result.capture.detected, 4);
  EXPECT_TRUE(result.capture.problems.empty()) << result.capture.problems.front();
  EXPECT_GE(result.stages["landmarks"]["detected"].get<int>() +
                result.stages["landmarks"]["recovered_from_neighbours"].get<int>() +
                result.stages["landmarks"]["recovered_from_projection"].get<int>(),
            17);  // 70% of the views

  // Against the truth: the default hand fit gives every joint a value and an interval (at this
  // small image size the DIPs' intervals are wide: those readings say so); what it measures is
  // within a clinically plain range.
  EXPECT_EQ(result.default_method, "robust+handfit+anatomical");
  ASSERT_EQ(result.angles.size(), 14u);
  for (const ResultAngle& a : result.angles) {
    EXPECT_TRUE(a.ci95_low && a.ci95_high) << a.finger << " " << a.joint;
    EXPECT_TRUE(a.angle_deg) << a.finger << " " << a.joint << ": " << a.why;
    EXPECT_TRUE(a.qc == "ok" || a.qc == "wide") << a.qc;
    if (a.qc == "wide") {
      EXPECT_NE(a.why.find("95% interval of"), std::string::npos) << a.why;
    }
  }
  const auto agreement = testing::agreement_with_truth(capture() / "truth" / "angles.csv", out / "angles.csv");
  EXPECT_GE(agreement.joints, 6u);
  const double mae = agreement.mae_deg;
  RecordProperty("mae_deg", std::to_string(mae));
  EXPECT_LT(mae, 10.0);

  // The same photos and options in a fresh workspace give the same numbers, to the byte (with
  // the cameras fixed: COLMAP's own repeatability is the poses stage's matter).
  const auto again = std::filesystem::temp_directory_path() / "hs_measure_test_again";
  std::filesystem::remove_all(again);
  run_measure(photos, again, quick_options());
  for (const char* file : {"angles.csv", "angles_all.csv"}) {
    EXPECT_EQ(read_text(out / file), read_text(again / file)) << file;
  }
  std::filesystem::remove_all(again);

  // A re-run with the same inputs runs no stage again.
  const auto before = stamps(out);
  run_measure(photos, out, quick_options());
  EXPECT_EQ(stamps(out), before);
  // A carving change re-runs carving only.
  MeasureOptions carve = quick_options();
  carve.carve.min_inside_fraction = 0.9;
  run_measure(photos, out, carve);
  const auto after = stamps(out);
  EXPECT_EQ(after.at("splats"), before.at("splats"));
  EXPECT_NE(after.at("cloud"), before.at("cloud"));
}

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  return fields;
}

// The methods angles_all.csv holds, in order of first appearance.
std::vector<std::string> methods_of(const std::filesystem::path& angles_csv) {
  std::istringstream in(read_text(angles_csv));
  std::string line;
  std::getline(in, line);
  const auto header = csv_fields(line);
  const auto column = std::find(header.begin(), header.end(), "method") - header.begin();
  std::vector<std::string> methods;
  while (std::getline(in, line)) {
    const auto fields = csv_fields(line);
    if (column >= static_cast<std::ptrdiff_t>(fields.size())) continue;
    if (std::find(methods.begin(), methods.end(), fields[column]) == methods.end()) {
      methods.push_back(fields[column]);
    }
  }
  return methods;
}

TEST(Measure, DefaultMethodNeedsNoSplats) {
  const auto photos = capture() / "images";
  const auto with = std::filesystem::temp_directory_path() / "hs_measure_test_with_splats";
  const auto without = std::filesystem::temp_directory_path() / "hs_measure_test_without";
  std::filesystem::remove_all(with);
  std::filesystem::remove_all(without);
  MeasureOptions plain = quick_options();
  plain.splats = false;
  EXPECT_FALSE(plain.needs_cloud());
  const MeasureResult result = run_measure(photos, without, plain);
  EXPECT_FALSE(std::filesystem::exists(without / "splats"));
  EXPECT_FALSE(std::filesystem::exists(without / "cloud"));
  EXPECT_TRUE(result.stages["splats"].contains("skipped"));
  EXPECT_FALSE(result.timings_s.contains("splats"));
  EXPECT_EQ(methods_of(without / "angles_all.csv"),
            (std::vector<std::string>{"robust+none+paper", "robust+none+anatomical",
                                      "robust+handfit+paper", "robust+handfit+anatomical"}));
  EXPECT_NE(read_text(without / "report.html").find("not needed"), std::string::npos)
      << "the report says why there is no cloud";

  // The default method reads no cloud: its angles are the same to the byte with the splats.
  run_measure(photos, with, quick_options());
  EXPECT_EQ(read_text(without / "angles.csv"), read_text(with / "angles.csv"));
  EXPECT_EQ(methods_of(with / "angles_all.csv").size(), 16u);

  // A method that reads the cloud trains the splats on its own.
  MeasureOptions paper = plain;
  paper.triangulation = Triangulation::kPaper;
  EXPECT_TRUE(paper.needs_cloud());
  run_measure(photos, without, paper);
  EXPECT_TRUE(std::filesystem::exists(without / "cloud" / "hand_points.ply"));
  // Back to the default method: the still-current cloud stays for the cloud methods of `sweep`...
  run_measure(photos, without, plain);
  EXPECT_TRUE(std::filesystem::exists(without / "cloud" / "hand_points.ply"));
  // ...but once the masks change it no longer follows from them and is removed, not left to
  // look current.
  plain.grabcut.iterations += 1;
  run_measure(photos, without, plain);
  EXPECT_FALSE(std::filesystem::exists(without / "splats"));
  EXPECT_FALSE(std::filesystem::exists(without / "cloud"));
  std::filesystem::remove_all(with);
  std::filesystem::remove_all(without);
}

TEST(Measure, RefusesTooFewRegisteredViews) {
  const auto out = std::filesystem::temp_directory_path() / "hs_measure_test_few";
  std::filesystem::remove_all(out);
  const auto photos = std::filesystem::temp_directory_path() / "hs_measure_test_few_photos";
  std::filesystem::remove_all(photos);
  std::filesystem::create_directories(photos);
  for (int v = 0; v < 5; ++v) {
    const std::string name = "view_00" + std::to_string(v) + ".png";
    std::filesystem::copy_file(capture() / "images" / name, photos / name);
  }
  // An earlier run's results in the folder: a failed run must not leave them looking like its own.
  const std::array<const char*, 5> results = {"result.json", "report.html", "angles.csv", "angles_all.csv", "joints.ply"};
  std::filesystem::create_directories(out);
  for (const char* name : results) std::ofstream(out / name) << "the run before\n";
  try {
    run_measure(photos, out, quick_options());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("5 of 5 views have camera poses"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out / "poses"));  // no stage that looks complete
  for (const char* name : results) EXPECT_FALSE(std::filesystem::exists(out / name)) << name;
}

// Photos of the table without the hand (the capture's hand painted out with the table's
// colour through its true masks): the landmarks stage fails saying what to check, and leaves
// no landmarks stage that looks complete.
TEST(Measure, NoHandInAnyPhotoIsAClearError) {
  const auto out = std::filesystem::temp_directory_path() / "hs_measure_test_no_hand";
  const auto photos = std::filesystem::temp_directory_path() / "hs_measure_test_no_hand_photos";
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(photos);
  std::filesystem::create_directories(photos);
  for (const auto& entry : std::filesystem::directory_iterator(capture() / "images")) {
    cv::Mat image = read_image_rgb(entry.path());
    cv::Mat hand = read_mask(capture() / "truth" / "masks" / entry.path().filename());
    cv::dilate(hand, hand, cv::Mat(), cv::Point(-1, -1), 8);
    image.setTo(cv::mean(image, ~hand), hand);
    write_image(photos / entry.path().filename(), image);
  }
  try {
    run_measure(photos, out, quick_options());
    FAIL() << "measured a hand that is not in the photos";
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("no hand found in any of the 24 views"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::exists(out / "poses" / ".stage.json"));
  EXPECT_FALSE(std::filesystem::exists(out / "landmarks"));
  EXPECT_FALSE(std::filesystem::exists(out / "result.json"));
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(photos);
}

// A second hand in the picture: a view with its mirror image beside it (a mirrored left hand
// is a right hand). MediaPipe finds both; the subject's side is kept, whichever is more confident.
TEST(Measure, ASecondHandInAViewIsPassedOver) {
  ViewLandmarkFinder finder(hands::HandLandmarkerOptions{});
  for (const char* name : {"view_002.png", "view_010.png", "view_020.png"}) {
    const cv::Mat view = read_image_rgb(capture() / "images" / name);
    cv::Mat mirrored, both;
    cv::flip(view, mirrored, 1);
    cv::hconcat(view, mirrored, both);
    const std::vector<std::vector<hands::Hand>> detections = {finder.detect(both)};
    ASSERT_EQ(detections[0].size(), 2u) << name;
    for (const Handedness side : {Handedness::kRight, Handedness::kLeft}) {
      const SubjectHand chosen = choose_subject_hand(detections, side);
      ASSERT_TRUE(chosen.views[0].found()) << name;
      // The capture's own (left) hand is in the picture's left half.
      const float wrist_x = chosen.views[0].hand.landmarks[0].x();
      EXPECT_EQ(wrist_x < 0.5f, side == Handedness::kLeft) << name << " wrist at " << wrist_x;
    }
  }
}

}  // namespace
}  // namespace hs
