#include "handsplatter/sfm/sift_matching.h"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/parallel.h"

namespace hs {
namespace {

// COLMAP scales each SIFT descriptor to length 512 before rounding to uint8.
constexpr double kUnitDot = 1.0 / (512.0 * 512.0);
// COLMAP's SiftMatching.max_error: the epipolar distance guided matching allows.
constexpr double kGuidedMaxErrorPx = 4.0;

struct Best {
  int index = -1;
  float dot = -1, second = -1;
};

// Angle between two descriptors from their dot product, as COLMAP's matcher computes it.
double angle_of(float dot) { return std::acos(std::min(static_cast<double>(dot) * kUnitDot, 1.0)); }

// Strictly greater: of equal dots the lower index wins, the same on every run.
void offer(Best& b, float dot, int index) {
  if (dot > b.dot) {
    b.second = b.dot;
    b.dot = dot;
    b.index = index;
  } else if (dot > b.second) {
    b.second = dot;
  }
}

bool passes(const Best& b, const SiftMatchOptions& o) {
  if (b.index < 0) return false;
  const double best = angle_of(b.dot);
  if (best > o.max_distance) return false;
  // With a single candidate there is no second: the ratio test passes.
  const double second = b.second < 0 ? std::numbers::pi / 2 : angle_of(b.second);
  return best < o.max_ratio * second;
}

struct Sqlite {
  sqlite3* db = nullptr;
  ~Sqlite() { sqlite3_close(db); }
};
struct Statement {
  sqlite3_stmt* s = nullptr;
  ~Statement() { sqlite3_finalize(s); }
};

void open_database(Sqlite& db, const std::filesystem::path& database, int flags) {
  if (sqlite3_open_v2(database.c_str(), &db.db, flags, nullptr) != SQLITE_OK) {
    throw Error(std::string("cannot open COLMAP's database (") + sqlite3_errmsg(db.db) + ")", database.string());
  }
}

void prepare(Sqlite& db, Statement& q, const char* sql, const std::filesystem::path& database) {
  if (sqlite3_prepare_v2(db.db, sql, -1, &q.s, nullptr) != SQLITE_OK) {
    throw Error(std::string("not a COLMAP database (") + sqlite3_errmsg(db.db) + ")", database.string());
  }
}

// A read-only query of a COLMAP database: opened, prepared, stepped row by row; done() checks
// the rows ended rather than failed.
struct ReadQuery {
  Sqlite db;
  Statement q;
  std::filesystem::path database;
  int step = SQLITE_OK;
  ReadQuery(const std::filesystem::path& path, const char* sql) : database(path) {
    open_database(db, database, SQLITE_OPEN_READONLY);
    prepare(db, q, sql, database);
  }
  bool next() { return (step = sqlite3_step(q.s)) == SQLITE_ROW; }
  void done();
};

void ReadQuery::done() {
  if (step != SQLITE_DONE) {
    throw Error(std::string("cannot read COLMAP's database (") + sqlite3_errmsg(db.db) + ")", database.string());
  }
}

// Each image's keypoint positions (COLMAP's first two float columns), by name; with `scales`,
// each keypoint's scale too: COLMAP's 6 columns are an affine shape (the mean of its two axes'
// lengths), its 4 columns x, y, scale, orientation (0 for 2 columns).
std::map<std::string, std::vector<Eigen::Vector2d>> read_keypoints(
    const std::filesystem::path& database, std::map<std::string, std::vector<double>>* scales = nullptr) {
  ReadQuery query(database,
                  "SELECT images.name, keypoints.rows, keypoints.cols, keypoints.data FROM images "
                  "JOIN keypoints ON images.image_id = keypoints.image_id");
  sqlite3_stmt* q = query.q.s;
  std::map<std::string, std::vector<Eigen::Vector2d>> out;
  while (query.next()) {
    const auto* name = reinterpret_cast<const char*>(sqlite3_column_text(q, 0));
    const std::int64_t rows = sqlite3_column_int64(q, 1), cols = sqlite3_column_int64(q, 2);
    const auto* data = static_cast<const float*>(sqlite3_column_blob(q, 3));
    if (rows < 0 || (rows > 0 && (cols < 2 || !data ||
                                  sqlite3_column_bytes(q, 3) != rows * cols * static_cast<std::int64_t>(sizeof(float))))) {
      throw Error("keypoints of image '" + std::string(name ? name : "") + "' do not fit their size", database.string());
    }
    auto& points = out[name ? name : ""];
    std::vector<double>* scale = scales ? &(*scales)[name ? name : ""] : nullptr;
    for (std::int64_t r = 0; r < rows; ++r) {
      const float* k = data + r * cols;
      points.emplace_back(k[0], k[1]);
      if (!scale) continue;
      scale->push_back(cols >= 6   ? 0.5 * (std::hypot(k[2], k[4]) + std::hypot(k[3], k[5]))
                       : cols >= 3 ? k[2]
                                   : 0.0);
    }
  }
  query.done();
  return out;
}

}  // namespace

std::vector<std::pair<int, int>> match_sift(const SiftDescriptors& a, const SiftDescriptors& b,
                                            const SiftMatchOptions& options,
                                            const std::function<bool(int, int)>& allowed) {
  std::vector<std::pair<int, int>> matches;
  if (a.rows() == 0 || b.rows() == 0) return matches;
  const Eigen::MatrixXf dots = a.cast<float>() * b.cast<float>().transpose();
  std::vector<Best> row(a.rows()), column(b.rows());
  for (Eigen::Index j = 0; j < dots.cols(); ++j) {
    for (Eigen::Index i = 0; i < dots.rows(); ++i) {
      if (allowed && !allowed(static_cast<int>(i), static_cast<int>(j))) continue;
      const float d = dots(i, j);
      offer(row[i], d, static_cast<int>(j));
      offer(column[j], d, static_cast<int>(i));
    }
  }
  for (int i = 0; i < static_cast<int>(row.size()); ++i) {
    if (!passes(row[i], options)) continue;
    const int j = row[i].index;
    if (options.cross_check && (!passes(column[j], options) || column[j].index != i)) continue;
    matches.emplace_back(i, j);
  }
  return matches;
}

void number_images_by_name(const std::filesystem::path& database) {
  Sqlite db;
  open_database(db, database, SQLITE_OPEN_READWRITE);
  auto exec = [&](const char* sql) {
    char* message = nullptr;
    if (sqlite3_exec(db.db, sql, nullptr, nullptr, &message) != SQLITE_OK) {
      const std::string why = message ? message : sqlite3_errmsg(db.db);
      sqlite3_free(message);
      sqlite3_exec(db.db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw Error("cannot renumber the images of COLMAP's database (" + why + ")", database.string());
    }
  };
  exec("BEGIN");
  {
    Statement q;
    if (sqlite3_prepare_v2(db.db, "SELECT COUNT(*) FROM matches", -1, &q.s, nullptr) != SQLITE_OK ||
        sqlite3_step(q.s) != SQLITE_ROW) {
      exec("ROLLBACK");
      throw Error(std::string("not a COLMAP database (") + sqlite3_errmsg(db.db) + ")", database.string());
    }
    if (sqlite3_column_int64(q.s, 0) != 0) {
      exec("ROLLBACK");
      throw Error("images cannot be renumbered once matched", database.string());
    }
  }
  // Through an offset, so that no two rows share an id half way (ids stay below COLMAP's 2^31-1).
  exec("CREATE TEMP TABLE hs_order AS SELECT image_id AS old, ROW_NUMBER() OVER (ORDER BY name) AS new "
       "FROM images");
  for (const char* table : {"images", "keypoints", "descriptors"}) {
    const std::string t = table;
    exec(("UPDATE " + t + " SET image_id = image_id + 1000000000").c_str());
    exec(("UPDATE " + t + " SET image_id = (SELECT new FROM hs_order WHERE old + 1000000000 = " + t +
          ".image_id)").c_str());
  }
  exec("UPDATE sqlite_sequence SET seq = (SELECT COUNT(*) FROM images) WHERE name = 'images'");
  exec("DROP TABLE hs_order");
  exec("COMMIT");
}

std::size_t blank_edge_descriptors(const std::filesystem::path& database) {
  std::map<std::string, std::vector<double>> scales;
  const auto keypoints = read_keypoints(database, &scales);
  std::map<std::string, Eigen::Vector2d> sizes;
  {
    ReadQuery query(database,
                    "SELECT images.name, cameras.width, cameras.height FROM images "
                    "JOIN cameras ON images.camera_id = cameras.camera_id");
    while (query.next()) {
      const auto* name = reinterpret_cast<const char*>(sqlite3_column_text(query.q.s, 0));
      sizes[name ? name : ""] = {sqlite3_column_double(query.q.s, 1), sqlite3_column_double(query.q.s, 2)};
    }
    query.done();
  }
  std::vector<std::pair<std::string, SiftDescriptors>> changed;
  std::size_t blanked = 0;
  for (auto& [image, d] : read_sift_descriptors(database)) {
    const auto points = keypoints.find(image);
    const auto size = sizes.find(image);
    if (d.rows() == 0 || points == keypoints.end() || size == sizes.end()) continue;
    if (points->second.size() != static_cast<std::size_t>(d.rows())) {
      throw Error("cannot blank the edge descriptors of COLMAP's database (descriptors of image '" + image +
                      "' do not match its keypoints)",
                  database.string());
    }
    const std::vector<double>& scale = scales.at(image);
    bool any = false;
    for (Eigen::Index r = 0; r < d.rows(); ++r) {
      const Eigen::Vector2d& k = points->second[r];
      const double margin = std::max(kEdgeMarginPx, scale[r]);
      if (k.x() < margin || k.y() < margin || k.x() > size->second.x() - margin || k.y() > size->second.y() - margin) {
        d.row(r).setZero();
        any = true;
        ++blanked;
      }
    }
    if (any) changed.emplace_back(image, std::move(d));
  }
  if (changed.empty()) return 0;
  Sqlite db;
  open_database(db, database, SQLITE_OPEN_READWRITE);
  auto fail = [&]() {
    const std::string why = sqlite3_errmsg(db.db);
    sqlite3_exec(db.db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw Error("cannot blank the edge descriptors of COLMAP's database (" + why + ")", database.string());
  };
  if (sqlite3_exec(db.db, "BEGIN", nullptr, nullptr, nullptr) != SQLITE_OK) fail();
  for (const auto& [image, d] : changed) {
    Statement u;
    if (sqlite3_prepare_v2(db.db, "UPDATE descriptors SET data = ? WHERE image_id = (SELECT image_id FROM images WHERE name = ?)",
                           -1, &u.s, nullptr) != SQLITE_OK ||
        sqlite3_bind_blob(u.s, 1, d.data(), static_cast<int>(d.size()), SQLITE_STATIC) != SQLITE_OK ||
        sqlite3_bind_text(u.s, 2, image.c_str(), -1, SQLITE_STATIC) != SQLITE_OK || sqlite3_step(u.s) != SQLITE_DONE) {
      fail();
    }
  }
  if (sqlite3_exec(db.db, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK) fail();
  return blanked;
}

std::vector<std::pair<int, int>> match_sift_guided(const SiftDescriptors& a, const SiftDescriptors& b,
                                                   const std::vector<Eigen::Vector2d>& points_a,
                                                   const std::vector<Eigen::Vector2d>& points_b,
                                                   const Eigen::Matrix3d& F, double max_error_px,
                                                   const SiftMatchOptions& options) {
  const double max_squared = max_error_px * max_error_px;
  return match_sift(a, b, options, [&](int i, int j) {
    const Eigen::Vector3d x1(points_a[i].x(), points_a[i].y(), 1.0);
    const Eigen::Vector3d x2(points_b[j].x(), points_b[j].y(), 1.0);
    const Eigen::Vector3d Fx1 = F * x1;
    const Eigen::Vector3d Ftx2 = F.transpose() * x2;
    const double e = x2.dot(Fx1);
    const double den = Fx1.x() * Fx1.x() + Fx1.y() * Fx1.y() + Ftx2.x() * Ftx2.x() + Ftx2.y() * Ftx2.y();
    return den > 0 && e * e / den <= max_squared;
  });
}

namespace {

// The fundamental matrix COLMAP's verification found for each pair that kept inliers, keyed by
// the two names in the database's order.
std::map<std::pair<std::string, std::string>, Eigen::Matrix3d> read_fundamentals(
    const std::filesystem::path& database) {
  ReadQuery query(database,
                  "SELECT a.name, b.name, g.F FROM two_view_geometries g "
                  "JOIN images a ON a.image_id = g.pair_id / 2147483647 "
                  "JOIN images b ON b.image_id = g.pair_id % 2147483647 WHERE g.rows > 0");
  sqlite3_stmt* q = query.q.s;
  std::map<std::pair<std::string, std::string>, Eigen::Matrix3d> out;
  while (query.next()) {
    if (sqlite3_column_bytes(q, 2) != 9 * static_cast<int>(sizeof(double))) continue;
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> F;
    std::memcpy(F.data(), sqlite3_column_blob(q, 2), sizeof(double) * 9);
    if (F.isZero()) continue;
    out[{reinterpret_cast<const char*>(sqlite3_column_text(q, 0)),
         reinterpret_cast<const char*>(sqlite3_column_text(q, 1))}] = F;
  }
  query.done();
  return out;
}

}  // namespace

std::vector<std::pair<std::string, SiftDescriptors>> read_sift_descriptors(
    const std::filesystem::path& database) {
  ReadQuery query(database,
                  "SELECT images.name, descriptors.rows, descriptors.cols, descriptors.data FROM images "
                  "JOIN descriptors ON images.image_id = descriptors.image_id ORDER BY images.image_id");
  sqlite3_stmt* q = query.q.s;
  std::vector<std::pair<std::string, SiftDescriptors>> out;
  while (query.next()) {
    const auto* name = reinterpret_cast<const char*>(sqlite3_column_text(q, 0));
    const std::int64_t rows = sqlite3_column_int64(q, 1);
    const std::int64_t cols = sqlite3_column_int64(q, 2);
    const void* blob = sqlite3_column_blob(q, 3);
    const std::int64_t bytes = sqlite3_column_bytes(q, 3);
    const std::string image = name ? name : "";
    if (rows < 0 || (rows > 0 && cols != 128) || bytes != rows * cols || (rows > 0 && !blob)) {
      throw Error("descriptors of image '" + image + "' are not " + std::to_string(rows) +
                      " x 128 bytes",
                  database.string());
    }
    SiftDescriptors d(rows, 128);
    if (rows > 0) std::memcpy(d.data(), blob, static_cast<std::size_t>(bytes));
    out.emplace_back(image, std::move(d));
  }
  query.done();
  return out;
}

std::size_t write_raw_matches(const std::filesystem::path& database,
                              const std::vector<std::pair<std::string, std::string>>& pairs,
                              const SiftMatchOptions& options, int threads,
                              const std::filesystem::path& list, const std::filesystem::path& guide) {
  const auto images = read_sift_descriptors(database);
  std::map<std::string, std::vector<Eigen::Vector2d>> keypoints;
  std::map<std::pair<std::string, std::string>, Eigen::Matrix3d> fundamentals;
  if (!guide.empty()) {
    keypoints = read_keypoints(database);
    fundamentals = read_fundamentals(guide);
  }
  std::map<std::string, const SiftDescriptors*> by_name;
  for (const auto& [name, d] : images) by_name[name] = &d;
  for (const auto& [first, second] : pairs) {
    for (const std::string* name : {&first, &second}) {
      if (!by_name.contains(*name)) {
        throw Error("no descriptors for image '" + *name + "'", database.string());
      }
    }
  }
  std::vector<std::vector<std::pair<int, int>>> matches(pairs.size());
  parallel_for(
      pairs.size(),
      [&](std::size_t begin, std::size_t end, int) {
        for (std::size_t p = begin; p < end; ++p) {
          const auto& [first, second] = pairs[p];
          // The database keys a pair in its id order; the other order takes F's transpose.
          std::optional<Eigen::Matrix3d> F;
          if (const auto it = fundamentals.find({first, second}); it != fundamentals.end()) F = it->second;
          if (const auto it = fundamentals.find({second, first}); it != fundamentals.end()) F = it->second.transpose();
          const auto points_a = keypoints.find(first), points_b = keypoints.find(second);
          if (F && points_a != keypoints.end() && points_b != keypoints.end() &&
              points_a->second.size() == static_cast<std::size_t>(by_name.at(first)->rows()) &&
              points_b->second.size() == static_cast<std::size_t>(by_name.at(second)->rows())) {
            matches[p] = match_sift_guided(*by_name.at(first), *by_name.at(second), points_a->second,
                                           points_b->second, *F, kGuidedMaxErrorPx, options);
          } else {
            matches[p] = match_sift(*by_name.at(first), *by_name.at(second), options);
          }
        }
      },
      std::max(threads, 1));
  std::ostringstream text;
  std::size_t total = 0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    text << pairs[p].first << ' ' << pairs[p].second << '\n';
    for (const auto& [i, j] : matches[p]) text << i << ' ' << j << '\n';
    text << '\n';
    total += matches[p].size();
  }
  write_text_atomic(list, text.str());
  return total;
}

}  // namespace hs
