#include "handsplatter/synth/realism.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <exiv2/exiv2.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <algorithm>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/image.h"
#include "handsplatter/io/colmap_model.h"
#include "handsplatter/synth/capture.h"
#include "handsplatter/synth/photo_file.h"

namespace hs {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path realism_scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("hs_realism_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

ArcOptions arc(int views) {
  ArcOptions a;
  a.views = views;
  return a;
}

TEST(Realism, NamesParseAndPrintBack) {
  EXPECT_EQ(parse_realism("studio"), Realism{});
  EXPECT_EQ(realism_name(parse_realism("clinic")), "clinic");
  EXPECT_EQ(realism_name(parse_realism("tremor,phone")), "phone,tremor");
  EXPECT_TRUE(parse_realism("setting").setting);
  EXPECT_THROW(parse_realism("cinema"), UsageError);
  EXPECT_THROW(parse_realism("phone,,x"), UsageError);
}

TEST(Realism, StudioDrawsNothing) {
  const CaptureConditions c = draw_capture_conditions(Realism{}, arc(24), 1.5, 9);
  EXPECT_FALSE(c.jpeg);
  EXPECT_EQ(c.arc.focal_35mm, 26.0);
  EXPECT_EQ(c.arc.radial_k, 0.0);
  EXPECT_EQ(c.arc.repeated_views, 0);
  EXPECT_EQ(c.setting.background, Background::kWood);
  EXPECT_TRUE(c.setting.props.empty());
  EXPECT_LT(c.setting.sleeve_from_mm, 0);
  ASSERT_EQ(c.views.size(), 24u);
  for (const ViewConditions& v : c.views) {
    EXPECT_EQ(v.exposure, 1.0);
    EXPECT_EQ(v.exif_orientation, 1);
    EXPECT_EQ(v.drift_mm, Eigen::Vector2d::Zero());
    EXPECT_EQ(v.pose_offset.flexion, JointAngles{}.flexion);
  }
}

TEST(Realism, ClinicDrawsFromTheCaptureSeedWithinTheDocumentedRanges) {
  const Realism clinic = parse_realism("clinic");
  const json a = conditions_to_json(draw_capture_conditions(clinic, arc(24), 1.5, 11));
  EXPECT_EQ(a, conditions_to_json(draw_capture_conditions(clinic, arc(24), 1.5, 11)));
  EXPECT_NE(a, conditions_to_json(draw_capture_conditions(clinic, arc(24), 1.5, 12)));
  std::set<int> tags;
  std::set<std::string> backgrounds;
  int blurred = 0, views = 0;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    const CaptureConditions c = draw_capture_conditions(clinic, arc(24), 1.5, seed);
    EXPECT_TRUE(c.jpeg);
    EXPECT_GE(c.arc.focal_35mm, 26.0);
    EXPECT_LE(c.arc.focal_35mm, 52.0);
    EXPECT_LE(std::abs(c.arc.radial_k), 0.04);
    EXPECT_EQ(c.arc.distance_jitter, 0.15);
    EXPECT_EQ(c.arc.repeated_views, 2);
    backgrounds.insert(std::string(background_name(c.setting.background)));
    // The live hand's offsets average to nothing: the truth is the mean pose.
    Eigen::Vector2d drift = Eigen::Vector2d::Zero();
    double pip = 0;
    for (const ViewConditions& v : c.views) {
      tags.insert(v.exif_orientation);
      drift += v.drift_mm;
      pip += v.pose_offset.flexion[2][1];
      EXPECT_LT(std::abs(v.pose_offset.flexion[2][1]), 4.0);
      EXPECT_LT(v.drift_mm.norm(), 12.0);
      blurred += v.defocus_sigma_px > 0 || v.motion_blur_px > 0;
      ++views;
    }
    EXPECT_LT(drift.norm(), 1e-9);
    EXPECT_LT(std::abs(pip), 1e-9);
  }
  EXPECT_EQ(tags, (std::set<int>{1, 3, 6, 8}));
  EXPECT_GE(backgrounds.size(), 5u);
  EXPECT_GT(blurred, views / 10);
  EXPECT_LT(blurred, views / 3);
  // A factor on its own leaves the others' draws as the studio's.
  const CaptureConditions phone = draw_capture_conditions(parse_realism("phone"), arc(24), 1.5, 3);
  EXPECT_EQ(phone.arc.distance_jitter, ArcOptions{}.distance_jitter);
  EXPECT_EQ(phone.setting.background, Background::kWood);
  EXPECT_EQ(phone.views[4].drift_mm, Eigen::Vector2d::Zero());
}

TEST(Realism, HandHeldPhotosAreUprightUnevenlySpacedAndSomeTakenTwice) {
  HandScene scene;
  scene.centre = Eigen::Vector3d(0, 0, 30);
  scene.palmar_world = Eigen::Vector3d::UnitY();
  const CaptureConditions held = draw_capture_conditions(parse_realism("handheld"), arc(24), 1.5, 5);
  const std::vector<View> views = make_arc_views(scene, held.arc, 17);
  ASSERT_EQ(views.size(), 24u);
  int close_pairs = 0;
  std::vector<double> steps;
  for (std::size_t i = 0; i < views.size(); ++i) {
    // The camera's down axis in the world points down (or level, straight overhead).
    const Eigen::Vector3d down = views[i].cam_from_world.rotation.toRotationMatrix().row(1);
    EXPECT_LT(down.z(), 0.1) << i;
    if (i > 0) {
      const double gap = (camera_centre(views[i].cam_from_world) - camera_centre(views[i - 1].cam_from_world)).norm();
      if (views[i].arc_deg == views[i - 1].arc_deg) {  // taken twice
        EXPECT_LT(gap, 7.0);
        ++close_pairs;
      } else {
        EXPECT_GT(gap, 5.0);
        steps.push_back(views[i].arc_deg - views[i - 1].arc_deg);
      }
    }
  }
  EXPECT_EQ(close_pairs, 2);
  const auto [lo, hi] = std::minmax_element(steps.begin(), steps.end());
  EXPECT_GT(*hi - *lo, 3.0);  // uneven (the even step is 7.6 degrees)
  // The studio's image x follows the hand, so views past the top are upside down.
  int upside_down = 0;
  for (const View& v : make_arc_views(scene, arc(24), 17)) {
    upside_down += v.cam_from_world.rotation.toRotationMatrix().row(1).z() > 0.1;
  }
  EXPECT_GT(upside_down, 5);
}

TEST(PhoneJpeg, StoresThePixelsTurnedAndTagsHowToTurnThemBack) {
  // An asymmetric picture: a bright block in the top left corner.
  cv::Mat rgb(60, 80, CV_8UC3, cv::Scalar(40, 90, 160));
  cv::rectangle(rgb, cv::Rect(0, 0, 20, 10), cv::Scalar(250, 250, 250), cv::FILLED);
  for (int tag : {1, 3, 6, 8}) {
    const fs::path path = realism_scratch("photo_" + std::to_string(tag) + ".jpg");
    write_phone_jpeg(path, rgb, 95, {"Google", "Pixel 7", 4.64, 26, tag});
    auto image = Exiv2::ImageFactory::open(path.string());
    image->readMetadata();
    const Exiv2::ExifData& exif = image->exifData();
    EXPECT_EQ(exif.findKey(Exiv2::ExifKey("Exif.Image.Orientation"))->toLong(), tag);
    EXPECT_EQ(exif.findKey(Exiv2::ExifKey("Exif.Image.Make"))->toString(), "Google");
    EXPECT_EQ(exif.findKey(Exiv2::ExifKey("Exif.Photo.FocalLengthIn35mmFilm"))->toLong(), 26);
    // Stored turned for 6 and 8; shown (EXIF applied) as it was drawn.
    EXPECT_EQ(image->pixelWidth(), tag == 6 || tag == 8 ? 60 : 80) << tag;
    const cv::Mat shown = read_image_rgb(path);
    ASSERT_EQ(shown.size(), rgb.size()) << tag;
    cv::Mat diff;
    cv::absdiff(shown, rgb, diff);
    EXPECT_LT(cv::mean(diff)[0], 4.0) << tag;
    EXPECT_GT(shown.at<cv::Vec3b>(3, 5)[0], 200) << tag;
  }
  EXPECT_THROW(write_phone_jpeg(realism_scratch("bad.jpg"), rgb, 90, {"a", "b", 1, 1, 5}), Error);
}

CaptureOptions clinic_capture() {
  CaptureOptions o;
  o.views = 6;
  o.width = 160;
  o.height = 120;
  o.samples_per_axis = 1;
  o.subdivision_levels = 1;
  o.seed = 21;
  o.realism = "clinic";
  o.anatomy = "random";
  o.pose = "claw";
  o.pose_spread_deg = 5;
  return o;
}

TEST(ClinicCapture, IsAPhonesPhotosOfALiveHandWithEveryViewsOwnTruth) {
  const fs::path dir = realism_scratch("clinic");
  write_capture(clinic_capture(), dir);
  const json capture = json::parse(read_file(dir / "truth/capture.json"));
  EXPECT_EQ(capture["realism"]["realism"], "clinic");
  EXPECT_EQ(capture["anatomy_source"], "random");
  EXPECT_NE(capture["anatomy"]["bone_length"]["index"][1].get<double>(), 1.0);
  const ColmapModel truth = read_colmap_model(dir / "truth");
  const json landmarks = json::parse(read_file(dir / "truth/landmarks2d.json"));
  const json poses = json::parse(read_file(dir / "truth/view_poses.json"));
  ASSERT_EQ(poses["views"].size(), 6u);
  int checked = 0;
  for (const auto& [id, image] : truth.images) {
    EXPECT_EQ(fs::path(image.name).extension(), ".jpg");
    EXPECT_TRUE(fs::exists(dir / "truth/masks" / fs::path(image.name).replace_extension(".png")));
    // Shown the right way up, at the camera's size, whatever the stored orientation.
    const cv::Mat shown = read_image_rgb(dir / "images" / image.name);
    EXPECT_EQ(shown.cols, 160);
    EXPECT_EQ(shown.rows, 120);
    const int v = static_cast<int>(id) - 1;
    const Camera& camera = truth.cameras.at(image.camera_id);
    // Each view's landmarks are its own pose's joints through its true camera.
    for (int l = 0; l < 21; ++l) {
      const json& p = landmarks["views"][v]["landmarks"][l];
      if (p["xy"].is_null()) continue;
      const json& x = poses["views"][v]["mediapipe21_xyz"][l];
      const Eigen::Vector3d world(x[0], x[1], x[2]);
      const Eigen::Vector2d px = camera.img_from_cam(image.cam_from_world * world);
      EXPECT_NEAR(px.x(), p["xy"][0].get<double>(), 1e-6);
      EXPECT_NEAR(px.y(), p["xy"][1].get<double>(), 1e-6);
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
  // The same seeds give the same files; another capture seed photographs the same hand again.
  const fs::path again = realism_scratch("clinic_again");
  write_capture(clinic_capture(), again);
  EXPECT_EQ(read_file(dir / "images/view_002.jpg"), read_file(again / "images/view_002.jpg"));
  EXPECT_EQ(read_file(dir / "truth/view_poses.json"), read_file(again / "truth/view_poses.json"));
  CaptureOptions other = clinic_capture();
  other.capture_seed = 99;
  const fs::path retake = realism_scratch("clinic_retake");
  write_capture(other, retake);
  EXPECT_EQ(read_file(dir / "truth/angles.csv"), read_file(retake / "truth/angles.csv"));
  EXPECT_NE(read_file(dir / "truth/cameras.txt"), read_file(retake / "truth/cameras.txt"));
  fs::remove_all(dir.parent_path());
}

}  // namespace
}  // namespace hs
