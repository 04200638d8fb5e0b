// SIFT matching that gives the same matches on every run: exact nearest neighbours between the
// descriptors COLMAP extracted (read from its SQLite database), with COLMAP's own tests (the
// angle between descriptors under max_distance, Lowe's ratio, a cross check), written as
// COLMAP's raw match list for its geometric verification (`matches_importer --match_type raw`).
// COLMAP 3.8's CPU matcher searches with FLANN's randomised kd-trees, unseeded, so the same photos
// gave different matches, poses and angles on each run (BENCHMARKS.md, repeatability); its mapper
// and its verification of given matches are repeatable. Descriptors are COLMAP's uint8 SIFT
// scaled to length 512: their dot products are integers below 2^24, exact in float, so the sums'
// order (SIMD, threads) cannot change a match.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace hs {

struct SiftMatchOptions {
  double max_ratio = 0.8;     // best / second-best angle (COLMAP's SiftMatching.max_ratio)
  double max_distance = 0.7;  // largest angle between matched descriptors, radians
  bool cross_check = true;    // keep a match only if each is the other's best
};

using SiftDescriptors = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 128, Eigen::RowMajor>;

// Feature index pairs (into a and b), in a's order. With `allowed`, only the pairs it accepts
// compete (guided matching): allowed(i, j) for a's feature i and b's feature j.
std::vector<std::pair<int, int>> match_sift(
    const SiftDescriptors& a, const SiftDescriptors& b, const SiftMatchOptions& options,
    const std::function<bool(int, int)>& allowed = nullptr);

// Guided matching as COLMAP's CPU matcher does it: a feature pair competes only when its
// squared Sampson error under the pair's verified fundamental matrix (x2' F x1 = 0, COLMAP's
// pixel coordinates) is at most max_error_px^2.
std::vector<std::pair<int, int>> match_sift_guided(const SiftDescriptors& a, const SiftDescriptors& b,
                                                   const std::vector<Eigen::Vector2d>& points_a,
                                                   const std::vector<Eigen::Vector2d>& points_b,
                                                   const Eigen::Matrix3d& F, double max_error_px,
                                                   const SiftMatchOptions& options);

// COLMAP numbers the images in the order its extraction threads finish them, which differs from
// run to run, and the mapper's choices (its first pair, its order of registration) follow the
// numbers. Renumbers them 1..n in name order, keypoints and descriptors with them. For a database
// without matches yet; hs::Error naming the database otherwise or when it cannot be changed.
void number_images_by_name(const std::filesystem::path& database);

// COLMAP 3.8's CPU extraction computes the descriptor of a keypoint on an image's last rows
// partly from memory past the image: the same photo gives a different descriptor on every run
// (measured: only keypoints within 2.5 px of the bottom edge, at most 0.42 of their scale from
// it), and a different descriptor can change a match and with it the poses. Sets to zero, which
// matches nothing, the descriptor of every keypoint nearer an edge of its image than
// max(kEdgeMarginPx, its scale). Returns how many. For a database without matches yet; hs::Error
// naming the database when it cannot be read or changed.
inline constexpr double kEdgeMarginPx = 3;
std::size_t blank_edge_descriptors(const std::filesystem::path& database);

// Every image's descriptors in a COLMAP database, by image name. hs::Error naming the database
// when it cannot be read or a descriptor blob does not fit its rows and columns.
std::vector<std::pair<std::string, SiftDescriptors>> read_sift_descriptors(
    const std::filesystem::path& database);

// Matches each pair of named images and writes COLMAP's raw match list ("name1 name2", then one
// "index1 index2" line per match, a blank line after each pair) to `list`. Returns the matches
// written. Names may not contain spaces (the list is split at them). With `guide`, a COLMAP
// database whose verification gave a pair a fundamental matrix, that pair is matched guided
// (match_sift_guided, COLMAP's 4 px); the others as without.
std::size_t write_raw_matches(const std::filesystem::path& database,
                              const std::vector<std::pair<std::string, std::string>>& pairs,
                              const SiftMatchOptions& options, int threads,
                              const std::filesystem::path& list,
                              const std::filesystem::path& guide = {});

}  // namespace hs
