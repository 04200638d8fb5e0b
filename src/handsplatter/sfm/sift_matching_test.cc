#include "handsplatter/sfm/sift_matching.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <array>
#include <cmath>
#include <numbers>
#include <fstream>
#include <random>
#include <sstream>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

// Random unit descriptors scaled to 512 and rounded, as COLMAP stores them.
SiftDescriptors random_descriptors(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  SiftDescriptors d(n, 128);
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix<double, 128, 1> v;
    for (int k = 0; k < 128; ++k) v[k] = std::pow(u(rng), 3);  // SIFT-like: mostly small
    v *= 512.0 / v.norm();
    for (int k = 0; k < 128; ++k) d(i, k) = static_cast<std::uint8_t>(std::min(255.0, std::round(v[k])));
  }
  return d;
}

// The definition, one pair at a time in double: COLMAP's angle, ratio and cross check.
std::vector<std::pair<int, int>> reference_matches(const SiftDescriptors& a, const SiftDescriptors& b,
                                                   const SiftMatchOptions& o) {
  auto best_of = [&](const SiftDescriptors& x, const SiftDescriptors& y, int i) {
    double best = -1, second = -1;
    int index = -1;
    for (int j = 0; j < y.rows(); ++j) {
      double dot = 0;
      for (int k = 0; k < 128; ++k) dot += double(x(i, k)) * double(y(j, k));
      if (dot > best) second = best, best = dot, index = j;
      else if (dot > second) second = dot;
    }
    const double angle = std::acos(std::min(best / (512.0 * 512.0), 1.0));
    const double second_angle = second < 0 ? std::numbers::pi / 2 : std::acos(std::min(second / (512.0 * 512.0), 1.0));
    return (angle <= o.max_distance && angle < o.max_ratio * second_angle) ? index : -1;
  };
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < a.rows(); ++i) {
    const int j = best_of(a, b, i);
    if (j < 0) continue;
    if (o.cross_check && best_of(b, a, j) != i) continue;
    out.emplace_back(i, j);
  }
  return out;
}

// b: a's descriptors, shuffled, with noise, plus unrelated ones.
SiftDescriptors noisy_copy(const SiftDescriptors& a, int extra, unsigned seed, std::vector<int>& where) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 6);
  const SiftDescriptors others = random_descriptors(extra, seed + 1);
  SiftDescriptors b(a.rows() + extra, 128);
  where.resize(a.rows());
  std::vector<int> order(b.rows());
  for (int i = 0; i < b.rows(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  for (int i = 0; i < a.rows(); ++i) {
    where[i] = order[i];
    for (int k = 0; k < 128; ++k) {
      b(order[i], k) = static_cast<std::uint8_t>(std::clamp(std::round(a(i, k) + noise(rng)), 0.0, 255.0));
    }
  }
  for (int e = 0; e < extra; ++e) b.row(order[a.rows() + e]) = others.row(e);
  return b;
}

TEST(SiftMatching, EqualsTheDefinitionAndFindsTheTrueCorrespondences) {
  const SiftDescriptors a = random_descriptors(300, 1);
  std::vector<int> where;
  const SiftDescriptors b = noisy_copy(a, 200, 2, where);
  for (const SiftMatchOptions& o : {SiftMatchOptions{}, SiftMatchOptions{0.9, 0.7, false},
                                    SiftMatchOptions{0.6, 0.3, true}}) {
    EXPECT_EQ(match_sift(a, b, o), reference_matches(a, b, o));
  }
  const auto matches = match_sift(a, b, {});
  int right = 0;
  for (const auto& [i, j] : matches) right += where[i] == j;
  EXPECT_GT(matches.size(), 250u);
  EXPECT_EQ(right, static_cast<int>(matches.size()));
}

TEST(SiftMatching, AnAmbiguousFeatureIsDroppedByTheRatioTest) {
  SiftDescriptors a = random_descriptors(2, 3);
  SiftDescriptors b(2, 128);
  b.row(0) = a.row(0);
  b.row(1) = a.row(0);  // two equally good partners for a's first feature
  EXPECT_TRUE(match_sift(a, b, {}).empty());
  EXPECT_TRUE(match_sift(a, SiftDescriptors(0, 128), {}).empty());
}

// Guided by the geometry, a decoy as good as the true partner but off its epipolar line no
// longer makes the match ambiguous.
TEST(SiftMatching, GuidedMatchingKeepsOnlyPairsOnTheirEpipolarLines) {
  // Cameras differing by a sideways step: epipolar lines are the image rows (F = [t]x, K = I).
  Eigen::Matrix3d F;
  F << 0, 0, 0, 0, 0, -1, 0, 1, 0;
  const SiftDescriptors a = random_descriptors(1, 20);
  SiftDescriptors b(2, 128);
  b.row(0) = a.row(0);
  b.row(1) = a.row(0);
  const std::vector<Eigen::Vector2d> pa = {{100, 50}};
  const std::vector<Eigen::Vector2d> pb = {{140, 51}, {120, 90}};  // on the row within 1 px; 40 px off
  EXPECT_TRUE(match_sift(a, b, {}).empty());
  EXPECT_EQ(match_sift_guided(a, b, pa, pb, F, 4.0, {}), (std::vector<std::pair<int, int>>{{0, 0}}));
  EXPECT_TRUE(match_sift_guided(a, b, pa, {{140, 60}, {120, 90}}, F, 4.0, {}).empty()) << "both off the line";
}

class SiftDatabase : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() /
            ("hs_sift_db_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".db");
    std::filesystem::remove(path_);
    ASSERT_EQ(sqlite3_open(path_.c_str(), &db_), SQLITE_OK);
    // COLMAP 3.8's tables, the columns we read.
    exec("CREATE TABLE images (image_id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT UNIQUE, camera_id INTEGER)");
    exec("CREATE TABLE descriptors (image_id INTEGER PRIMARY KEY, rows INTEGER, cols INTEGER, data BLOB)");
    exec("CREATE TABLE keypoints (image_id INTEGER PRIMARY KEY, rows INTEGER, cols INTEGER, data BLOB)");
    exec("CREATE TABLE matches (pair_id INTEGER PRIMARY KEY, rows INTEGER, cols INTEGER, data BLOB)");
  }
  void TearDown() override {
    sqlite3_close(db_);
    std::filesystem::remove(path_);
  }
  void exec(const std::string& sql) { ASSERT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sql; }
  void add(int id, const std::string& name, const SiftDescriptors& d, int cols = 128) {
    exec("INSERT INTO images VALUES (" + std::to_string(id) + ", '" + name + "', 1)");
    sqlite3_stmt* s = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db_, "INSERT INTO descriptors VALUES (?, ?, ?, ?)", -1, &s, nullptr), SQLITE_OK);
    sqlite3_bind_int(s, 1, id);
    sqlite3_bind_int(s, 2, static_cast<int>(d.rows()));
    sqlite3_bind_int(s, 3, cols);
    sqlite3_bind_blob(s, 4, d.data(), static_cast<int>(d.size()), SQLITE_TRANSIENT);
    ASSERT_EQ(sqlite3_step(s), SQLITE_DONE);
    sqlite3_finalize(s);
  }
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

TEST_F(SiftDatabase, WritesCOLMAPsRawMatchListTheSameOnEveryRun) {
  const SiftDescriptors a = random_descriptors(80, 5);
  std::vector<int> where;
  add(1, "a.png", a);
  add(2, "b.png", noisy_copy(a, 40, 6, where));
  add(3, "c.png", random_descriptors(50, 7));
  const auto list = path_.parent_path() / (path_.stem().string() + ".txt");
  const std::vector<std::pair<std::string, std::string>> pairs = {{"a.png", "b.png"}, {"b.png", "c.png"}};
  const std::size_t n = write_raw_matches(path_, pairs, {}, 2, list);
  std::ifstream in(list);
  std::stringstream text;
  text << in.rdbuf();
  const std::string first = text.str();
  EXPECT_EQ(first.rfind("a.png b.png\n", 0), 0u);
  EXPECT_NE(first.find("\n\nb.png c.png\n"), std::string::npos);
  EXPECT_GT(n, 60u);
  EXPECT_EQ(write_raw_matches(path_, pairs, {}, 1, list), n);  // any thread count, same list
  std::ifstream again(list);
  std::stringstream second;
  second << again.rdbuf();
  EXPECT_EQ(second.str(), first);
  std::filesystem::remove(list);
  EXPECT_THROW(write_raw_matches(path_, {{"a.png", "zz.png"}}, {}, 1, list), Error);
}

TEST_F(SiftDatabase, ImagesAreNumberedByNameWithTheirFeatures) {
  const SiftDescriptors b = random_descriptors(3, 10), c = random_descriptors(4, 11), a = random_descriptors(5, 12);
  add(1, "b.png", b);  // the order a run's extraction threads happened to finish in
  add(2, "c.png", c);
  add(3, "a.png", a);
  for (int id : {1, 2, 3}) exec("INSERT INTO keypoints VALUES (" + std::to_string(id) + ", " + std::to_string(id) + ", 6, NULL)");
  number_images_by_name(path_);
  const auto images = read_sift_descriptors(path_);  // in id order
  ASSERT_EQ(images.size(), 3u);
  EXPECT_EQ(images[0].first, "a.png");
  EXPECT_EQ(images[1].first, "b.png");
  EXPECT_EQ(images[2].first, "c.png");
  EXPECT_EQ(images[0].second, a);
  EXPECT_EQ(images[2].second, c);
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db_, "SELECT rows FROM keypoints WHERE image_id = 1", -1, &s, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(s, 0), 3) << "a.png's keypoints (its old id 3) moved with it";
  sqlite3_finalize(s);
  exec("INSERT INTO matches VALUES (1, 0, 2, NULL)");
  EXPECT_THROW(number_images_by_name(path_), Error);
}

TEST_F(SiftDatabase, DescriptorsAtTheImagesEdgesAreBlanked) {
  exec("CREATE TABLE cameras (camera_id INTEGER PRIMARY KEY, model INTEGER, width INTEGER, height INTEGER, "
       "params BLOB, prior_focal_length INTEGER)");
  exec("INSERT INTO cameras VALUES (1, 2, 100, 80, NULL, 0)");
  const SiftDescriptors d = random_descriptors(6, 13);
  add(1, "a.png", d);
  // x, y and an affine shape of scale s turned by 30 degrees: (s cos, -s sin, s sin, s cos).
  auto keypoint = [](float x, float y, float s) {
    const float c = s * std::cos(0.5236f), n = s * std::sin(0.5236f);
    return std::array<float, 6>{x, y, c, -n, n, c};
  };
  const std::vector<std::array<float, 6>> points = {
      keypoint(50, 40, 2),    // inside
      keypoint(50, 79.4f, 2), // on the last row
      keypoint(1.5f, 40, 1),  // on the first column
      keypoint(50, 75, 6),    // 5 px from the bottom: nearer than its scale
      keypoint(50, 70, 2),    // 10 px from it: kept
      keypoint(97.5f, 2.5f, 1)};  // in a corner
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db_, "INSERT INTO keypoints VALUES (1, 6, 6, ?)", -1, &s, nullptr), SQLITE_OK);
  sqlite3_bind_blob(s, 1, points.data(), static_cast<int>(points.size() * sizeof(points[0])), SQLITE_TRANSIENT);
  ASSERT_EQ(sqlite3_step(s), SQLITE_DONE);
  sqlite3_finalize(s);
  EXPECT_EQ(blank_edge_descriptors(path_), 4u);
  const SiftDescriptors after = read_sift_descriptors(path_).front().second;
  for (int r : {1, 2, 3, 5}) EXPECT_TRUE((after.row(r).array() == 0).all()) << "row " << r;
  EXPECT_EQ(after.row(0), d.row(0));
  EXPECT_EQ(after.row(4), d.row(4));
  // A blank descriptor matches nothing, itself included.
  EXPECT_EQ(match_sift(after, after, {}).size(), 2u);
  EXPECT_EQ(blank_edge_descriptors(path_), 4u) << "the same rows again";
  EXPECT_EQ(read_sift_descriptors(path_).front().second, after);

  exec("UPDATE keypoints SET rows = 7");  // 7 x 6 claimed for 6 rows' floats
  try {
    blank_edge_descriptors(path_);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("keypoints of image 'a.png'"), std::string::npos) << e.what();
    EXPECT_EQ(e.where(), path_.string());
  }
  EXPECT_EQ(read_sift_descriptors(path_).front().second, after) << "nothing changed by the failed call";
}

TEST_F(SiftDatabase, BrokenDatabasesAreErrorsNamingThem) {
  add(1, "a.png", random_descriptors(4, 8), 64);  // 4 x 64 claimed for 512 bytes
  try {
    read_sift_descriptors(path_);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("descriptors of image 'a.png'"), std::string::npos) << e.what();
    EXPECT_EQ(e.where(), path_.string());
  }
  EXPECT_THROW(read_sift_descriptors("/nonexistent/database.db"), Error);
  const auto not_db = path_.parent_path() / "hs_sift_not_a_database.db";
  std::ofstream(not_db) << "hello";
  EXPECT_THROW(read_sift_descriptors(not_db), Error);
  std::filesystem::remove(not_db);
}

}  // namespace
}  // namespace hs
