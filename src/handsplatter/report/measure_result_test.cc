#include "handsplatter/report/measure_result.h"

#include <gtest/gtest.h>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

using nlohmann::json;

MeasureResult some_result() {
  MeasureResult r;
  r.subject = "s01";
  r.hand = "right";
  r.hand_source = "mediapipe";
  r.default_method = "robust+none+anatomical";
  r.angles = {{.finger = "index", .joint = "PIP", .angle_deg = 41.5, .ci95_low = 39.0,
               .ci95_high = 44.0, .method = "robust+none+anatomical", .views = 18, .qc = "ok", .why = ""},
              {.finger = "small", .joint = "DIP", .method = "robust+none+anatomical", .views = 2,
               .qc = "failed", .why = "seen in 2 views"}};
  r.points["robust+none"] = std::vector<ResultPoint>(21);
  r.points["robust+none"][3].position = std::array<double, 3>{1, 2, 3};
  r.points["robust+none"][3].reprojection_px = 1.5;
  r.views = {{.name = "a.png", .landmarks = "detected", .mask = true}};
  r.hand_frame = ResultHandFrame{.centroid = {1, 2, 3}, .axis = {0, 0, 1}, .length = 0.2};
  r.photos = "/photos";
  r.skipped_photos = {"x.txt: not an image file"};
  r.capture = {.views = 20, .positions = 2, .arc_deg = 6.5, .detected = 3,
               .problems = {"the 20 registered views were taken from 2 positions"}};
  TakenFrames v;
  v.frames = {{3, 0.1, 0.2, "frame_00003.png"}};
  r.video = v;
  r.stages = {{"poses", {{"registered", 20}}}};
  r.timings_s = {{"poses", 12.5}};
  r.stages_reused = {{"poses", true}};
  r.options = {{"max_size", 1280}};
  return r;
}

std::string error_of(const std::string& text) {
  try {
    parse_measure_result(text, "ws/result.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "ws/result.json");
    return e.what_part();
  }
  ADD_FAILURE() << "no error for " << text;
  return "";
}

TEST(MeasureResult, RoundTripsEveryField) {
  const MeasureResult r = some_result();
  const std::string text = measure_result_text(r);
  const MeasureResult back = parse_measure_result(text, "x");
  EXPECT_EQ(measure_result_text(back), text);
  EXPECT_EQ(back.angles[0].ci95_high, 44.0);
  EXPECT_FALSE(back.angles[1].angle_deg.has_value());
  ASSERT_NE(back.default_points(), nullptr);
  EXPECT_EQ((*back.default_points())[3].position, (std::array<double, 3>{1, 2, 3}));
  EXPECT_FALSE((*back.default_points())[0].reprojection_px.has_value());
  ASSERT_TRUE(back.video.has_value());
  EXPECT_EQ(back.video->frames[0].name, "frame_00003.png");
  EXPECT_TRUE(back.stages_reused.at("poses"));
  EXPECT_EQ(back.capture.problems, r.capture.problems);
  EXPECT_EQ(back.capture.arc_deg, 6.5);
  // Empty optionals are written as null, so a reader sees every field.
  EXPECT_TRUE(json::parse(measure_result_text(MeasureResult{})).at("video").is_null());
}

TEST(MeasureResult, SaysWhyNothingWasMeasured) {
  MeasureResult r = some_result();
  EXPECT_FALSE(r.nothing_measured().has_value()) << "the index PIP has an angle";
  r.angles[0].angle_deg.reset();
  r.angles[0].qc = "failed";
  r.angles[0].why = "not determined by the views";
  EXPECT_EQ(*r.nothing_measured(), "the 20 registered views were taken from 2 positions");
  r.capture.problems.clear();
  EXPECT_EQ(*r.nothing_measured(),
            "every joint failed its checks (the reasons are in angles.csv; the first, index PIP: "
            "not determined by the views)");
  r.angles[1].why = r.angles[0].why;
  EXPECT_EQ(*r.nothing_measured(), "not determined by the views");
}

TEST(MeasureResult, RefusesAnotherVersionOrAHandEditedFileNamingIt) {
  json j = some_result();
  EXPECT_NE(error_of("{not json").find("is not JSON"), std::string::npos);
  EXPECT_NE(error_of("[1, 2]").find("not a JSON object"), std::string::npos);
  json old = j;
  old.erase("format");  // what every HandSplatter before the format field wrote
  EXPECT_NE(error_of(old.dump()).find("another HandSplatter version (format none; this one reads 3)"),
            std::string::npos);
  old["format"] = 2;  // before the verdicts (qc ok, wide, failed and why)
  EXPECT_NE(error_of(old.dump()).find("format 2"), std::string::npos);
  old["format"] = 4;
  EXPECT_NE(error_of(old.dump()).find("format 4"), std::string::npos);
  json edited = j;
  edited.erase("angles");
  EXPECT_NE(error_of(edited.dump()).find("angles"), std::string::npos);
  edited = j;
  edited["angles"][0]["angle_deg"] = "41.5";
  EXPECT_NE(error_of(edited.dump()).find("malformed result.json"), std::string::npos);
  edited = j;
  edited["points"]["robust+none"][3]["position"] = {1, 2};
  EXPECT_NE(error_of(edited.dump()).find("malformed result.json"), std::string::npos);
}

TEST(MeasureResult, AMissingFileIsAnErrorNamingIt) {
  try {
    read_measure_result("/nonexistent/result.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "/nonexistent/result.json");
  }
}

}  // namespace
}  // namespace hs
