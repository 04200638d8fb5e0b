#include "handsplatter/io/transforms_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

using nlohmann::json;

std::vector<TransformsFrame> read_string(const std::string& text) {
  std::istringstream in(text);
  return read_transforms_json(in, "transforms.json");
}

std::string error_of(const std::string& text) {
  try {
    read_string(text);
  } catch (const Error& e) {
    return e.where() + " | " + e.what_part();
  }
  return {};
}

json matrix_json(const Eigen::Matrix4d& m) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

json basic_file(const Eigen::Matrix4d& c2w) {
  return {{"fl_x", 500.0}, {"fl_y", 510.0}, {"cx", 320.0}, {"cy", 240.0}, {"w", 640}, {"h", 480},
          {"frames", {{{"file_path", "images/frame_00001.png"}, {"transform_matrix", matrix_json(c2w)}}}}};
}

// A camera at (0, 0, 5) in the OpenGL convention with identity rotation looks down -z, at the
// origin; in COLMAP's convention the origin is then 5 units in front (+z), world +x is image
// right and world +y (OpenGL up) is image up, i.e. camera -y.
TEST(TransformsJson, HandComputedFrame) {
  Eigen::Matrix4d c2w = Eigen::Matrix4d::Identity();
  c2w(2, 3) = 5;
  const auto frames = read_string(basic_file(c2w).dump());
  ASSERT_EQ(frames.size(), 1u);
  const TransformsFrame& f = frames[0];
  EXPECT_EQ(f.file_path, "images/frame_00001.png");
  EXPECT_EQ(f.camera.model, CameraModel::kPinhole);
  EXPECT_EQ(f.camera.params, (std::vector<double>{500, 510, 320, 240}));
  const Rigid3& pose = f.cam_from_world;
  EXPECT_LT((pose * Eigen::Vector3d(0, 0, 0) - Eigen::Vector3d(0, 0, 5)).norm(), 1e-12);
  EXPECT_LT((pose * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 0, 5)).norm(), 1e-12);
  EXPECT_LT((pose * Eigen::Vector3d(0, 1, 0) - Eigen::Vector3d(0, -1, 5)).norm(), 1e-12);
  EXPECT_LT((camera_centre(pose) - Eigen::Vector3d(0, 0, 5)).norm(), 1e-12);
}

// A known COLMAP pose, written out the way nerfstudio's colmap_to_json does (c2w = inverse,
// then the camera's y and z columns negated), must come back as the same pose; and a world
// point must land on the same pixel through our camera as through an OpenGL projection.
TEST(TransformsJson, RoundTripAgainstKnownColmapPoses) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  json file = basic_file(Eigen::Matrix4d::Identity());
  file["frames"] = json::array();
  std::vector<Rigid3> poses;
  for (int i = 0; i < 6; ++i) {
    const Rigid3 cam_from_world(Eigen::Quaterniond{g(rng), g(rng), g(rng), g(rng)}.normalized(),
                                Eigen::Vector3d{g(rng), g(rng), 4 + g(rng)});
    poses.push_back(cam_from_world);
    Eigen::Matrix4d c2w = Eigen::Matrix4d::Identity();
    c2w.topRows<3>() = cam_from_world.inverse().matrix();
    c2w.block<3, 2>(0, 1) *= -1;
    file["frames"].push_back({{"file_path", "f" + std::to_string(i) + ".png"},
                              {"transform_matrix", matrix_json(c2w)}});
  }
  const auto frames = read_string(file.dump());
  ASSERT_EQ(frames.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    // JSON keeps doubles exactly; the tolerance covers matrix -> quaternion -> matrix rounding.
    EXPECT_LT((frames[i].cam_from_world.matrix() - poses[i].matrix()).cwiseAbs().maxCoeff(), 1e-12);

    // Independent check of the convention: project with the OpenGL matrix directly.
    const Eigen::Vector3d point_in_world(0.3, -0.2, 0.1);
    Eigen::Matrix4d c2w = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) c2w(r, c) = file["frames"][i]["transform_matrix"][r][c].get<double>();
    }
    const Eigen::Vector4d p_gl = c2w.inverse() * point_in_world.homogeneous();
    const double depth = -p_gl.z();  // OpenGL looks down -z
    const Eigen::Vector2d pixel_gl(500 * p_gl.x() / depth + 320, -510 * p_gl.y() / depth + 240);
    const Eigen::Vector2d pixel = frames[i].camera.img_from_cam(frames[i].cam_from_world * point_in_world);
    EXPECT_LT((pixel - pixel_gl).norm(), 1e-9);
  }
}

TEST(TransformsJson, IntrinsicsPerFrameAngleFallbackAndDistortion) {
  json file = {
      {"camera_angle_x", 1.0},
      {"w", 800},
      {"h", 600},
      {"k1", 0.1},
      {"p2", 0.01},
      {"frames",
       {{{"file_path", "a.png"}, {"transform_matrix", matrix_json(Eigen::Matrix4d::Identity())}},
        {{"file_path", "b.png"}, {"fl_x", 900.0}, {"cx", 410.5}, {"w", 820}, {"k1", 0.0}, {"p2", 0.0},
         {"transform_matrix", matrix_json(Eigen::Matrix4d::Identity())}}}}};
  const auto frames = read_string(file.dump());
  ASSERT_EQ(frames.size(), 2u);
  const double f = 0.5 * 800 / std::tan(0.5);
  EXPECT_EQ(frames[0].camera.model, CameraModel::kOpenCV);  // distortion present, no camera_model
  EXPECT_EQ(frames[0].camera.params, (std::vector<double>{f, f, 400, 300, 0.1, 0, 0, 0.01}));
  EXPECT_EQ(frames[1].camera.model, CameraModel::kPinhole);
  EXPECT_EQ(frames[1].camera.width, 820);
  EXPECT_EQ(frames[1].camera.params, (std::vector<double>{900, 900, 410.5, 300}));
}

TEST(TransformsJson, MalformedFilesAreClearErrors) {
  const Eigen::Matrix4d id = Eigen::Matrix4d::Identity();
  EXPECT_NE(error_of("{\"frames\": [1, 2,, 3]}").find("transforms.json at byte 17 | malformed JSON"),
            std::string::npos) << error_of("{\"frames\": [1, 2,, 3]}");
  // Found by the fuzzer: nlohmann reports a number overflow as out_of_range, not a parse error.
  EXPECT_NE(error_of("5e555").find("transforms.json | malformed JSON: number overflow"), std::string::npos)
      << error_of("5e555");
  EXPECT_NE(error_of("[]").find("must hold a JSON object"), std::string::npos);
  EXPECT_NE(error_of("{}").find("missing 'frames'"), std::string::npos);

  json file = basic_file(id);
  file.erase("fl_x");
  EXPECT_NE(error_of(file.dump()).find("transforms.json frames[0] | missing 'fl_x'"), std::string::npos);
  file = basic_file(id);
  file.erase("h");
  EXPECT_NE(error_of(file.dump()).find("missing 'h'"), std::string::npos);
  file = basic_file(id);
  file["w"] = "640";
  EXPECT_NE(error_of(file.dump()).find("'w' must be a number"), std::string::npos);
  file = basic_file(id);
  file["frames"][0].erase("transform_matrix");
  EXPECT_NE(error_of(file.dump()).find("missing 'transform_matrix'"), std::string::npos);
  file = basic_file(id);
  file["frames"][0].erase("file_path");
  EXPECT_NE(error_of(file.dump()).find("missing 'file_path'"), std::string::npos);
  file = basic_file(2 * id);  // scaled: last row 0 0 0 2
  EXPECT_NE(error_of(file.dump()).find("last row"), std::string::npos);
  Eigen::Matrix4d scaled = id;
  scaled(0, 0) = 2;
  EXPECT_NE(error_of(basic_file(scaled).dump()).find("not orthonormal"), std::string::npos);
  file = basic_file(id);
  file["frames"][0]["transform_matrix"][1] = {0, 1};
  EXPECT_NE(error_of(file.dump()).find("4x4"), std::string::npos);
  file = basic_file(id);
  file["camera_model"] = "OPENCV_FISHEYE";
  EXPECT_NE(error_of(file.dump()).find("unsupported camera_model 'OPENCV_FISHEYE'"), std::string::npos);
  file = basic_file(id);
  file["k3"] = 0.2;
  EXPECT_NE(error_of(file.dump()).find("'k3' is not supported"), std::string::npos);
  file = basic_file(id);
  file["fl_x"] = -5;
  EXPECT_NE(error_of(file.dump()).find("focal"), std::string::npos);
  EXPECT_THROW(read_transforms_json("/nonexistent/transforms.json"), Error);
}

}  // namespace
}  // namespace hs
