#include "handsplatter/synth/capture.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/image.h"
#include "handsplatter/io/colmap_model.h"
#include "handsplatter/io/mesh_ply.h"

namespace hs {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Small enough that the whole suite renders in seconds, big enough for landmarks to land on
// distinct pixels.
CaptureOptions small_capture() {
  CaptureOptions o;
  o.views = 5;
  o.width = 160;
  o.height = 120;
  o.samples_per_axis = 2;
  o.subdivision_levels = 1;
  o.seed = 42;
  return o;
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("hs_synth_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  return p;
}

class Capture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(scratch("capture"));
    rows_ = new std::vector<AngleRow>(write_capture(small_capture(), *dir_));
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_->parent_path());
    delete dir_;
    delete rows_;
  }
  static fs::path* dir_;
  static std::vector<AngleRow>* rows_;
};
fs::path* Capture::dir_ = nullptr;
std::vector<AngleRow>* Capture::rows_ = nullptr;

TEST_F(Capture, WritesEveryFileTheIssueLists) {
  for (const char* f : {"truth/cameras.txt", "truth/images.txt", "truth/points3D.txt",
                        "truth/joints3d.json", "truth/landmarks2d.json", "truth/angles.csv",
                        "truth/hand_mesh.ply", "truth/capture.json"}) {
    EXPECT_TRUE(fs::is_regular_file(*dir_ / f)) << f;
  }
  for (int i = 0; i < 5; ++i) {
    const std::string name = "view_00" + std::to_string(i) + ".png";
    const cv::Mat rgb = read_image_rgb(*dir_ / "images" / name);
    EXPECT_EQ(rgb.cols, 160);
    EXPECT_EQ(rgb.rows, 120);
    const cv::Mat mask = read_mask(*dir_ / "truth/masks" / name);
    // The hand covers a real part of every view, but not all of it.
    const double covered = cv::countNonZero(mask) / double(mask.total());
    EXPECT_GT(covered, 0.03) << name;
    EXPECT_LT(covered, 0.7) << name;
  }
  EXPECT_EQ(rows_->size(), 15u);
  const TriangleMesh mesh = read_mesh_ply(*dir_ / "truth/hand_mesh.ply");
  EXPECT_GT(mesh.faces.size(), 5000u);
}

TEST_F(Capture, ProjectingTheTruthWithTheTrueCamerasGivesTheLandmarks) {
  const ColmapModel model = read_colmap_model(*dir_ / "truth");
  const json joints = json::parse(read_file(*dir_ / "truth/joints3d.json"));
  const json landmarks = json::parse(read_file(*dir_ / "truth/landmarks2d.json"));
  ASSERT_EQ(model.images.size(), 5u);
  ASSERT_EQ(landmarks["views"].size(), 5u);
  ASSERT_EQ(joints["mediapipe21"].size(), 21u);
  for (const auto& [id, image] : model.images) {
    const json* view = nullptr;
    for (const auto& v : landmarks["views"]) {
      if (v["image"] == image.name) view = &v;
    }
    ASSERT_NE(view, nullptr) << image.name;
    const Camera& camera = model.cameras.at(image.camera_id);
    for (int l = 0; l < 21; ++l) {
      const auto xyz = joints["mediapipe21"][l]["xyz"];
      const Eigen::Vector3d x(xyz[0], xyz[1], xyz[2]);
      const Eigen::Vector2d px = camera.img_from_cam(image.cam_from_world * x);
      const auto& xy = (*view)["landmarks"][l]["xy"];
      // Text files carry 17 significant digits for poses; a 1e-6 px residual is rounding only.
      EXPECT_NEAR(px.x(), xy[0].get<double>(), 1e-6);
      EXPECT_NEAR(px.y(), xy[1].get<double>(), 1e-6);
    }
  }
}

TEST_F(Capture, VisibleJointsFallInsideTheMasks) {
  const json landmarks = json::parse(read_file(*dir_ / "truth/landmarks2d.json"));
  int visible = 0, occluded = 0;
  for (const auto& v : landmarks["views"]) {
    const cv::Mat mask = read_mask(*dir_ / "truth/masks" / v["image"].get<std::string>());
    for (const auto& p : v["landmarks"]) {
      if (p["occluded"].get<bool>()) {
        ++occluded;
        continue;
      }
      ++visible;
      const int col = static_cast<int>(p["xy"][0].get<double>());
      const int row = static_cast<int>(p["xy"][1].get<double>());
      // The ray through the landmark hits the skin, so its pixel is hand; a mask pixel is hand
      // when half its samples are, so a landmark on the very edge may sit one pixel outside.
      bool inside = false;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int r = std::clamp(row + dy, 0, mask.rows - 1), c = std::clamp(col + dx, 0, mask.cols - 1);
          inside |= mask.at<std::uint8_t>(r, c) > 0;
        }
      }
      EXPECT_TRUE(inside) << v["image"] << " landmark " << p["index"];
    }
  }
  // Over an arc from the palm to the back, most points are seen and some are hidden.
  EXPECT_GT(visible, 50);
  EXPECT_GT(occluded, 5);
}

TEST_F(Capture, ReadsBackTheTrueLandmarksItWrote) {
  const json landmarks = json::parse(read_file(*dir_ / "truth/landmarks2d.json"));
  const auto views = read_true_landmarks(*dir_ / "truth/landmarks2d.json");
  ASSERT_EQ(views.size(), landmarks["views"].size());
  int hidden = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const json& written = landmarks["views"][v];
    EXPECT_EQ(views[v].image, written["image"].get<std::string>());
    for (int l = 0; l < 21; ++l) {
      const json& p = written["landmarks"][l];
      ASSERT_TRUE(views[v].pixels[l].has_value());
      EXPECT_EQ(views[v].pixels[l]->x(), p["xy"][0].get<double>());
      EXPECT_EQ(views[v].pixels[l]->y(), p["xy"][1].get<double>());
      EXPECT_EQ(views[v].occluded[l], p["occluded"].get<bool>());
      hidden += views[v].occluded[l];
    }
  }
  EXPECT_GT(hidden, 0);  // some joints are hidden in some view, so the flags are really read
}

TEST(TrueLandmarks, RefusesMalformedFilesNamingThem) {
  json good = {{"views", json::array({{{"image", "view_000.png"}, {"landmarks", json::array()}}})}};
  for (int l = 0; l < 21; ++l) {
    good["views"][0]["landmarks"].push_back({{"xy", {1.0 * l, 2.0}}, {"occluded", false}});
  }
  good["views"][0]["landmarks"][4]["xy"] = nullptr;  // behind the camera
  const auto views = parse_true_landmarks(good.dump(), "good.json");
  ASSERT_EQ(views.size(), 1u);
  EXPECT_FALSE(views[0].pixels[4].has_value());
  EXPECT_DOUBLE_EQ(views[0].pixels[5]->x(), 5.0);

  json short_view = good;
  short_view["views"][0]["landmarks"].erase(20);
  json bad_xy = good;
  bad_xy["views"][0]["landmarks"][2]["xy"] = "here";
  json no_views = {{"width", 960}};
  const std::vector<std::string> bad = {"", "{\"views\": [", "[1, 2]", short_view.dump(), bad_xy.dump(),
                                        no_views.dump(), good.dump().substr(0, 200)};
  for (const std::string& text : bad) {
    try {
      parse_true_landmarks(text, "truth/landmarks2d.json");
      ADD_FAILURE() << "accepted: " << text.substr(0, 60);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.where()).find("landmarks2d.json"), std::string::npos) << e.what();
    }
  }
}

TEST(TrueJoints, ReadsEachViewsPoseAndRefusesMalformedFilesNamingThem) {
  json joints = {{"mediapipe21", json::array()}};
  json views = {{"views", json::array({{{"image", "view_001.png"}, {"mediapipe21_xyz", json::array()}}})}};
  for (int l = 0; l < 21; ++l) {
    joints["mediapipe21"].push_back({{"xyz", {1.0 * l, 2.0, 3.0}}});
    views["views"][0]["mediapipe21_xyz"].push_back({1.0 * l, 2.0, 4.0});
  }
  const TrueJoints mean_only = parse_true_joints(joints.dump(), "", "truth");
  EXPECT_TRUE(mean_only.per_view.empty());
  EXPECT_EQ(mean_only.view("view_001.png")[7], Eigen::Vector3d(7, 2, 3));
  const TrueJoints both = parse_true_joints(joints.dump(), views.dump(), "truth");
  EXPECT_EQ(both.view("view_001.png")[7], Eigen::Vector3d(7, 2, 4));
  EXPECT_EQ(both.view("view_000.png")[7], Eigen::Vector3d(7, 2, 3));  // a view without its own pose

  json short_joints = joints;
  short_joints["mediapipe21"].erase(3);
  json bad_xyz = joints;
  bad_xyz["mediapipe21"][2]["xyz"] = {1.0, 2.0};
  json no_name = views;
  no_name["views"][0].erase("image");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"", ""}, {"[1]", ""}, {short_joints.dump(), ""}, {bad_xyz.dump(), ""}, {"{\"mediapipe21\": 5}", ""},
      {joints.dump(), "{\"views\": [1]}"}, {joints.dump(), no_name.dump()}, {joints.dump(), views.dump().substr(0, 50)}};
  for (const auto& [a, b] : bad) {
    try {
      parse_true_joints(a, b, "subject_03/truth");
      ADD_FAILURE() << "accepted: " << a.substr(0, 40) << " / " << b.substr(0, 40);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.where()).find("subject_03/truth"), std::string::npos) << e.what();
    }
  }
}

TEST_F(Capture, ReadsBackTheTrueJointsItWrote) {
  const TrueJoints joints = read_true_joints(*dir_ / "truth");
  const json file = json::parse(read_file(*dir_ / "truth/joints3d.json"));
  for (int l = 0; l < 21; ++l) {
    const auto xyz = file["mediapipe21"][l]["xyz"].get<std::array<double, 3>>();
    EXPECT_EQ(joints.mean[l], Eigen::Vector3d(xyz[0], xyz[1], xyz[2])) << l;
  }
}

TEST_F(Capture, TheSameSeedGivesIdenticalFiles) {
  const fs::path again = scratch("again");
  write_capture(small_capture(), again);
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(*dir_)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), *dir_);
    EXPECT_EQ(read_file(entry.path()), read_file(again / rel)) << rel;
    ++compared;
  }
  EXPECT_GT(compared, 15);
  CaptureOptions other = small_capture();
  other.seed = 43;
  const fs::path different = scratch("different");
  write_capture(other, different);
  EXPECT_NE(read_file(*dir_ / "images/view_000.png"), read_file(different / "images/view_000.png"));
}

TEST_F(Capture, RefusesAFolderInUseAndLeavesNoPartialCapture) {
  EXPECT_THROW(write_capture(small_capture(), *dir_), Error);
  const fs::path bad = scratch("bad_pose");
  const fs::path pose = scratch("pose.json");
  fs::create_directories(pose.parent_path());
  std::ofstream(pose) << R"({"index": {"PIP": 200}})";
  CaptureOptions o = small_capture();
  o.pose = pose.string();
  EXPECT_THROW(write_capture(o, bad), Error);
  EXPECT_FALSE(fs::exists(bad));
  for (const auto& entry : fs::directory_iterator(bad.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
  }
}

TEST(CaptureOptions, RejectsOutOfRangeValues) {
  CaptureOptions o;
  o.skin_tone = 7;
  EXPECT_THROW(o.validate(), UsageError);
  o = CaptureOptions{};
  o.views = 0;
  EXPECT_THROW(o.validate(), UsageError);
  o = CaptureOptions{};
  o.subject_scale = std::nan("");
  EXPECT_THROW(o.validate(), UsageError);
}

TEST(Landmarks, MapToTheRigJoints) {
  EXPECT_EQ(rig_joint_of_landmark(0), 0);
  EXPECT_EQ(rig_joint_of_landmark(4), 4);
  EXPECT_EQ(rig_joint_of_landmark(5), 6);
  EXPECT_EQ(rig_joint_of_landmark(8), 9);
  EXPECT_EQ(rig_joint_of_landmark(9), 11);
  EXPECT_EQ(rig_joint_of_landmark(20), 24);
}

}  // namespace
}  // namespace hs
