// `measure` on a video end to end: a short, small synthetic sweep (real renderer, real ffmpeg,
// stored with a rotation tag as a phone stores it) through frame choice, the real COLMAP, the
// landmarks and the angles, against the sweep's per-frame truth.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "handsplatter/core/error.h"
#include "handsplatter/pipeline/workspace.h"
#include "handsplatter/io/colmap_model.h"
#include "handsplatter/pipeline/measure.h"
#include "handsplatter/sfm/pose_error.h"
#include "handsplatter/pipeline/measure_testing.h"
#include "handsplatter/synth/capture.h"

namespace hs {
namespace {

namespace fs = std::filesystem;

const fs::path& sweep() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / "hs_measure_video_sweep";
    fs::remove_all(d);
    CaptureOptions o;
    o.width = 640;
    o.height = 480;
    o.seed = 3;
    o.realism = "handheld";  // a phone held upright, carried round the table
    o.video = "sweep.mp4";
    o.sweep.seconds = 6;
    o.sweep.fps = 8;
    o.sweep.rotation_deg = 90;
    write_capture(o, d);
    return d;
  }();
  return dir;
}

TEST(MeasureVideo, SweepToAngles) {
  const fs::path video = sweep() / "sweep.mp4";
  const std::string digest_before = files_digest({video});
  const auto entries_before = std::distance(fs::directory_iterator(sweep()), {});
  const fs::path out = fs::temp_directory_path() / "hs_measure_video_out";
  fs::remove_all(out);
  MeasureOptions o;
  o.video.frames = 24;
  const MeasureResult result = run_measure(video, out, o);

  EXPECT_EQ(files_digest({video}), digest_before);
  EXPECT_EQ(std::distance(fs::directory_iterator(sweep()), {}), entries_before) << "nothing beside the video";
  EXPECT_EQ(result.subject, "sweep");
  ASSERT_TRUE(result.video.has_value());
  const TakenFrames& taken = *result.video;
  EXPECT_EQ(taken.total_frames, 48);
  EXPECT_EQ(taken.rotation_deg, 90);
  EXPECT_EQ(taken.width, 640) << "the tag turned the stored 480 x 640 frames upright";
  EXPECT_EQ(taken.height, 480);
  EXPECT_GE(taken.frames.size(), 20u);
  for (const TakenFrame& f : taken.frames) EXPECT_TRUE(fs::exists(out / "images" / f.name)) << f.name;

  // The frames' names are the truth's: COLMAP's cameras against the true ones of those frames.
  const PoseErrorReport poses =
      compare_poses(read_colmap_model(out / "poses" / "sparse"), read_colmap_model(sweep() / "truth"));
  EXPECT_GE(poses.views.size(), 18u);
  const double radius_mm = 270;
  EXPECT_LT(poses.median_centre_error, 0.02 * radius_mm);
  EXPECT_LT(poses.median_rotation_deg, 1.0);

  const auto agreement = testing::agreement_with_truth(sweep() / "truth" / "angles.csv", out / "angles.csv");
  EXPECT_GE(agreement.joints, 6u);  // the hand fit's readings with a value
  const double mae = agreement.mae_deg;
  RecordProperty("mae_deg", std::to_string(mae));
  EXPECT_LT(mae, 12.0);

  // Run again: every stage is reused, and the report says which frames were taken.
  const MeasureResult again = run_measure(video, out, o);
  for (const auto& [stage, reused] : again.stages_reused) EXPECT_TRUE(reused) << stage;
  std::ifstream report_file(out / "report.html");
  const std::string report((std::istreambuf_iterator<char>(report_file)), {});
  EXPECT_NE(report.find(taken.frames.front().name), std::string::npos);
  EXPECT_NE(report.find("frames taken"), std::string::npos);
  std::cout << "video sweep: " << taken.frames.size() << " frames, " << poses.views.size()
            << " registered, median camera error " << poses.median_centre_error << " mm, MAE " << mae
            << " deg\n";
}

TEST(MeasureVideo, ANonVideoIsRefusedAndNothingIsLeft) {
  const fs::path dir = fs::temp_directory_path() / "hs_measure_video_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "hand.mp4") << "a text file with a video's name\n";
  const fs::path out = dir / "out";
  try {
    run_measure(dir / "hand.mp4", out, MeasureOptions{});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(e.where().find("hand.mp4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a video"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "images" / ".stage.json"));
  EXPECT_FALSE(fs::exists(out / "result.json"));
  // A file that is neither photos nor a video.
  std::ofstream(dir / "notes.txt") << "x\n";
  try {
    run_measure(dir / "notes.txt", dir / "out2", MeasureOptions{});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nor a video"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hs
