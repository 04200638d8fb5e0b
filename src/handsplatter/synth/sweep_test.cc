#include "handsplatter/synth/sweep.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "handsplatter/core/error.h"
#include "handsplatter/synth/hand_asset.h"

namespace hs {
namespace {

HandScene plain_scene() {
  HandScene scene;
  scene.centre = Eigen::Vector3d(0, 0, 30);
  scene.palmar_world = Eigen::Vector3d::UnitY();
  return scene;
}

CaptureConditions keyframes(const SweepOptions& o, const char* realism = "handheld") {
  ArcOptions arc;
  arc.views = sweep_keyframes(o);
  arc.width = 640;
  arc.height = 480;
  return draw_capture_conditions(parse_realism(realism), arc, 1.5, 11);
}

TEST(Sweep, FramesAtTheRateAlongTheArcWithoutJumps) {
  SweepOptions o;
  o.seconds = 4;
  o.fps = 25;
  const HandScene scene = plain_scene();
  const auto frames = make_sweep(scene, keyframes(o), o, 3);
  ASSERT_EQ(frames.size(), 100u);
  const ArcOptions arc = keyframes(o).arc;
  EXPECT_NEAR(frames.front().view.arc_deg, arc.end_margin_deg, 1e-9);
  EXPECT_NEAR(frames.back().view.arc_deg, 180 - arc.end_margin_deg, 2.0);
  double fastest = 0;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    EXPECT_NEAR(frames[i].time_s, i / 25.0, 1e-12);
    EXPECT_GE(frames[i].view.arc_deg, frames[i - 1].view.arc_deg);
    const double step = (camera_centre(frames[i].view.cam_from_world) -
                         camera_centre(frames[i - 1].view.cam_from_world)).norm();
    fastest = std::max(fastest, step);
    // A person's arm: no frame-to-frame jump (the photos' arc has 20 mm or more between views).
    EXPECT_LT(step, 20.0) << i;
    // The hand stays in the picture.
    const Eigen::Vector3d in_cam = frames[i].view.cam_from_world * scene.centre;
    ASSERT_GT(in_cam.z(), 0);
    const Eigen::Vector2d px = frames[i].view.camera.img_from_cam(in_cam);
    EXPECT_GT(px.x(), 0.15 * 640);
    EXPECT_LT(px.x(), 0.85 * 640);
  }
  // Starts and ends at rest, fastest half way: twice the mean speed.
  const double mean_step = 3.14159 * 270 * (1 - 2 * arc.end_margin_deg / 180) / 100;
  EXPECT_GT(fastest, 1.5 * mean_step);
  EXPECT_LT(fastest, 3.5 * mean_step);
}

TEST(Sweep, MotionBlurAndRollingShutterFollowTheCamerasMotion) {
  SweepOptions o;
  o.seconds = 3;
  o.fps = 30;
  const HandScene scene = plain_scene();
  auto blur_of = [&](const SweepOptions& opt) {
    double sum = 0;
    for (const auto& f : make_sweep(scene, keyframes(opt), opt, 3)) sum += f.conditions.motion_blur_px;
    return sum;
  };
  SweepOptions still = o;
  still.shutter_s = 0;
  EXPECT_EQ(blur_of(still), 0.0);
  SweepOptions steady = o;
  steady.shake_deg = 0;
  SweepOptions shaky = o;
  shaky.shake_deg = 1.0;
  EXPECT_GT(blur_of(o), blur_of(steady));
  EXPECT_GT(blur_of(shaky), 2 * blur_of(o));

  const auto frames = make_sweep(scene, keyframes(o), o, 3);
  const auto& f = frames[45];
  const double readout_path = (camera_centre(f.rows.first_row) - camera_centre(f.rows.last_row)).norm();
  EXPECT_GT(readout_path, 0.1);
  // The middle row's pose is the truth: about half way between the first and last rows' (the
  // path curves and sways).
  const Eigen::Vector3d mid = 0.5 * (camera_centre(f.rows.first_row) + camera_centre(f.rows.last_row));
  EXPECT_LT((mid - camera_centre(f.view.cam_from_world)).norm(), 0.25 * readout_path);
  SweepOptions global = o;
  global.readout_s = 0;
  const auto g = make_sweep(scene, keyframes(global), global, 3)[45];
  EXPECT_LT((camera_centre(g.rows.first_row) - camera_centre(g.rows.last_row)).norm(), 1e-12);
}

TEST(Sweep, LiveHandAndExposureDriftSmoothly) {
  SweepOptions o;
  o.seconds = 5;
  o.fps = 30;
  const auto frames = make_sweep(plain_scene(), keyframes(o, "clinic"), o, 3);
  double largest_step = 0, range_lo = 1e9, range_hi = -1e9;
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const double a = frames[i].conditions.pose_offset.flexion[2][1];
    const double b = frames[i - 1].conditions.pose_offset.flexion[2][1];
    largest_step = std::max(largest_step, std::abs(a - b));
    range_lo = std::min(range_lo, a);
    range_hi = std::max(range_hi, a);
    EXPECT_LT(std::abs(frames[i].conditions.exposure - frames[i - 1].conditions.exposure), 0.05);
  }
  EXPECT_GT(range_hi - range_lo, 0.3) << "the joint does move";
  EXPECT_LT(largest_step, 0.25 * (range_hi - range_lo)) << "but not from frame to frame";
}

TEST(Sweep, OptionsOutOfRangeAreUsageErrors) {
  for (auto edit : std::vector<void (*)(SweepOptions&)>{
           [](SweepOptions& o) { o.seconds = 0.5; }, [](SweepOptions& o) { o.fps = 1; },
           [](SweepOptions& o) { o.shutter_s = 0.1; }, [](SweepOptions& o) { o.readout_s = -1; },
           [](SweepOptions& o) { o.shake_deg = 9; }, [](SweepOptions& o) { o.rotation_deg = 45; },
           [](SweepOptions& o) { o.seconds = 120; o.fps = 120; }}) {
    SweepOptions o;
    edit(o);
    EXPECT_THROW(o.check(), UsageError);
  }
  EXPECT_NO_THROW(SweepOptions{}.check());
}

// Under a rolling shutter each row sees from its own moment: with the camera turning, the middle
// rows match a global-shutter picture from the middle pose and the top and bottom rows do not.
TEST(RollingShutter, EachRowSeesFromItsOwnReadout) {
  const HandAsset asset = load_hand_asset(Handedness::kLeft);
  const HandRig rig(asset, SubjectShape{});
  const HandScene scene = build_hand_scene(rig, rig.bind_angles(), 3, 0, 1);
  ArcOptions arc;
  arc.width = 160;
  arc.height = 120;
  const View view = arc_view(scene, arc, arc_camera(arc), 60, ArcJitter{});
  RenderOptions ro;
  ro.samples_per_axis = 1;
  ro.noise_sigma = 0;
  const Renderer renderer(scene);
  const cv::Mat global = renderer.render(view, ro).rgb;
  auto turned = [&](double deg) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(deg * 3.14159265358979 / 180, Eigen::Vector3d::UnitY()));
    return Rigid3(q, Eigen::Vector3d::Zero()) * view.cam_from_world;
  };
  RenderOptions same = ro;
  same.rolling_shutter = RenderOptions::RollingShutter{view.cam_from_world, view.cam_from_world};
  cv::Mat d;
  cv::absdiff(renderer.render(view, same).rgb, global, d);
  EXPECT_LT(cv::mean(d)[0], 0.5);
  RenderOptions rolling = ro;
  rolling.rolling_shutter = RenderOptions::RollingShutter{turned(-4), turned(4)};
  const cv::Mat rs = renderer.render(view, rolling).rgb;
  auto row_diff = [&](int r0, int r1) {
    cv::Mat diff;
    cv::absdiff(rs.rowRange(r0, r1), global.rowRange(r0, r1), diff);
    return cv::mean(diff)[0];
  };
  EXPECT_LT(row_diff(59, 61), 1.0);
  EXPECT_GT(row_diff(0, 10), 3 * std::max(row_diff(59, 61), 0.3));
  EXPECT_GT(row_diff(110, 120), 3 * std::max(row_diff(59, 61), 0.3));
}

}  // namespace
}  // namespace hs
