// compare_poses against a reference built by hand: a truth arc of cameras, the same arc moved by
// a known similarity (what SfM's free gauge does), then single views disturbed by known amounts.
#include "handsplatter/sfm/pose_error.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// Eight cameras on a 160 degree arc of radius 400 around the origin, each looking at it.
ColmapModel truth_arc() {
  ColmapModel model;
  for (int i = 0; i < 8; ++i) {
    const double a = (-80 + 160.0 * i / 7) * kDeg;
    const Eigen::Vector3d centre(400 * std::sin(a), -400 * std::cos(a), 120 + 10 * i);
    const Eigen::Vector3d forward = -centre.normalized();
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d down = forward.cross(right);
    Eigen::Matrix3d world_from_cam;
    world_from_cam << right, down, forward;
    const Eigen::Matrix3d r = world_from_cam.transpose();
    ColmapImage image;
    image.camera_id = 1;
    image.name = "view_00" + std::to_string(i) + ".jpg";
    image.cam_from_world = Rigid3::from_matrix(r, -r * centre);
    model.images[i + 1] = image;
  }
  return model;
}

// The same cameras in a world moved by x' = s R x + t; camera frames scale with the world.
ColmapModel moved(const ColmapModel& model, double s, const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  ColmapModel out;
  for (const auto& [id, image] : model.images) {
    ColmapImage copy = image;
    copy.name = std::filesystem::path(image.name).replace_extension(".png").string();
    const Eigen::Matrix3d rc = image.cam_from_world.rotation.toRotationMatrix() * r.transpose();
    copy.cam_from_world = Rigid3::from_matrix(rc, s * image.cam_from_world.translation - rc * t);
    out.images[id + 100] = copy;
  }
  return out;
}

const Eigen::Matrix3d kTurn = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
const Eigen::Vector3d kShift(3, -2, 5);

TEST(PoseError, AnExactSimilarityLeavesNoErrorAndIsRecovered) {
  const ColmapModel truth = truth_arc();
  const PoseErrorReport report = compare_poses(moved(truth, 0.01, kTurn, kShift), truth);
  ASSERT_EQ(report.views.size(), 8u);  // .png found against .jpg truth: matched by stem
  EXPECT_TRUE(report.missing.empty());
  EXPECT_NEAR(report.scale, 100, 1e-9);
  EXPECT_LT(report.max_centre_error, 1e-9);
  EXPECT_LT(report.max_rotation_deg, 1e-6);
}

TEST(PoseError, ATurnedCameraShowsItsAngleOnlyThere) {
  const ColmapModel truth = truth_arc();
  ColmapModel found = moved(truth, 0.01, kTurn, kShift);
  // Turn view 3 by 2 degrees about its own optical axis, keeping its centre.
  ColmapImage& view = found.images.at(104);
  const Eigen::Vector3d centre = camera_centre(view.cam_from_world);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                            view.cam_from_world.rotation.toRotationMatrix();
  view.cam_from_world = Rigid3::from_matrix(r, -r * centre);
  const PoseErrorReport report = compare_poses(found, truth);
  for (const auto& v : report.views) {
    EXPECT_NEAR(v.rotation_deg, v.name == "view_003.png" ? 2.0 : 0.0, 1e-6) << v.name;
    EXPECT_LT(v.centre_error, 1e-9) << v.name;
  }
  EXPECT_NEAR(report.max_rotation_deg, 2.0, 1e-6);
  EXPECT_NEAR(report.median_rotation_deg, 0.0, 1e-6);
}

TEST(PoseError, AMovedCentreIsTheLargestErrorAndMissingViewsAreListed) {
  const ColmapModel truth = truth_arc();
  ColmapModel found = moved(truth, 1, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  found.images.erase(101);
  ColmapImage& view = found.images.at(106);
  const Eigen::Matrix3d r = view.cam_from_world.rotation.toRotationMatrix();
  view.cam_from_world.translation -= r * Eigen::Vector3d(0, 0, 20);  // 20 units up
  const PoseErrorReport report = compare_poses(found, truth);
  ASSERT_EQ(report.missing, std::vector<std::string>{"view_000.jpg"});
  ASSERT_EQ(report.views.size(), 7u);
  const auto worst = std::max_element(report.views.begin(), report.views.end(),
                                      [](auto& a, auto& b) { return a.centre_error < b.centre_error; });
  EXPECT_EQ(worst->name, "view_005.png");
  // Least squares spreads the 20 units over all seven views; the moved one keeps most of it.
  EXPECT_GT(worst->centre_error, 10);
  EXPECT_LT(worst->centre_error, 20);
}

TEST(PoseError, TooFewOrCollinearViewsAreErrors) {
  ColmapModel truth = truth_arc();
  ColmapModel two;
  two.images[1] = truth.images.at(1);
  two.images[2] = truth.images.at(2);
  EXPECT_THROW(compare_poses(two, truth), Error);
  ColmapModel line;
  for (int i = 0; i < 4; ++i) {
    ColmapImage image = truth.images.at(1);
    image.name = "view_00" + std::to_string(i) + ".jpg";
    image.cam_from_world.translation = Eigen::Vector3d(10.0 * i, 0, 0);
    line.images[i + 1] = image;
  }
  EXPECT_THROW(compare_poses(line, line), Error);
}

}  // namespace
}  // namespace hs
