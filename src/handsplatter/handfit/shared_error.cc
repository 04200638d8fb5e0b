#include "handsplatter/handfit/shared_error.h"

#include <algorithm>
#include <array>
#include <cassert>

namespace hs::handfit {
namespace {

// `bench/shared_error.py COHORT WORKSPACES fit_qc_off.csv --table` on the WebXR record cohort of
// 2026-12-23 (20 subjects, clinic realism, every pose group): per kind and curl class, the SD
// along, across and sideways (landmark_frame). A class with fewer than five landmarks takes the
// class below's values (the thumb is never curled 60 deg in that cohort).
constexpr std::array<std::array<std::array<double, 3>, 3>, 9> kShare = {{
    {{{0.214, 0.052, 0.072}, {0.213, 0.045, 0.064}, {0.213, 0.045, 0.064}}},  // wrist
    {{{0.053, 0.020, 0.036}, {0.053, 0.020, 0.036}, {0.053, 0.020, 0.036}}},  // thumb CMC
    {{{0.037, 0.015, 0.030}, {0.037, 0.015, 0.030}, {0.037, 0.015, 0.030}}},  // thumb MCP
    {{{0.119, 0.018, 0.030}, {0.119, 0.018, 0.030}, {0.119, 0.018, 0.030}}},  // thumb IP
    {{{0.137, 0.024, 0.029}, {0.137, 0.024, 0.029}, {0.137, 0.024, 0.029}}},  // thumb tip
    {{{0.091, 0.037, 0.034}, {0.085, 0.055, 0.045}, {0.042, 0.052, 0.064}}},  // MCP
    {{{0.041, 0.091, 0.026}, {0.034, 0.064, 0.021}, {0.113, 0.071, 0.064}}},  // PIP
    {{{0.060, 0.064, 0.031}, {0.053, 0.057, 0.031}, {0.127, 0.163, 0.071}}},  // DIP
    {{{0.066, 0.052, 0.032}, {0.082, 0.068, 0.052}, {0.160, 0.159, 0.113}}},  // tip
}};

// From the same run: per axis, the correlation between the errors of a digit's four landmarks
// (base, MCP or PIP, IP or DIP, tip), the thumb's and the fingers' apart, pooled over the curl
// classes. Uncentred, as the intervals need the second moment: a finger's points sit on its
// back and its sides together, so neighbours' errors across and sideways go together (0.7-0.9).
using Correlation = std::array<std::array<double, 4>, 4>;
constexpr std::array<std::array<Correlation, 3>, 2> kCorrelation = {{
    {{
        {{{1.00, 0.69, -0.68, -0.14}, {0.69, 1.00, -0.16, 0.38}, {-0.68, -0.16, 1.00, 0.79}, {-0.14, 0.38, 0.79, 1.00}}},  // along
        {{{1.00, 0.00, 0.02, -0.31}, {0.00, 1.00, 0.25, 0.65}, {0.02, 0.25, 1.00, 0.46}, {-0.31, 0.65, 0.46, 1.00}}},  // across
        {{{1.00, 0.26, 0.55, 0.65}, {0.26, 1.00, 0.74, 0.47}, {0.55, 0.74, 1.00, 0.86}, {0.65, 0.47, 0.86, 1.00}}},  // sideways
    }},
    {{
        {{{1.00, 0.15, -0.48, -0.02}, {0.15, 1.00, 0.30, 0.06}, {-0.48, 0.30, 1.00, 0.63}, {-0.02, 0.06, 0.63, 1.00}}},  // along
        {{{1.00, 0.50, 0.52, 0.44}, {0.50, 1.00, 0.80, 0.43}, {0.52, 0.80, 1.00, 0.82}, {0.44, 0.43, 0.82, 1.00}}},  // across
        {{{1.00, 0.34, 0.01, -0.01}, {0.34, 1.00, 0.68, 0.41}, {0.01, 0.68, 1.00, 0.88}, {-0.01, 0.41, 0.88, 1.00}}},  // sideways
    }},
}};

// What the table and the correlations leave out (the axes' dependence on each other, the
// digits' on each other) one factor makes up: the one that makes 95% of the WebXR record's
// intervals hold the truth (bench/interval_factor.py on bench_rescore's tables, BENCHMARKS.md
// "Intervals that cover"). MakeHuman's record took no part in it.
constexpr double kIndependenceScale = 0.93;

}  // namespace

Eigen::Matrix3d landmark_frame(const HandLandmarks3& joints, int landmark) {
  assert(landmark >= 0 && landmark < 21);
  const Eigen::Vector3d lateral = (joints[5] - joints[17]).normalized();
  const Eigen::Vector3d normal = (joints[5] - joints[0]).cross(joints[17] - joints[0]).normalized();
  Eigen::Vector3d along, side = lateral, other = normal;
  if (landmark == 0) {
    along = (joints[9] - joints[0]).normalized();
  } else {
    const int i = (landmark - 1) % 4;  // 0 the finger's base (thumb CMC, finger MCP) .. 3 its tip
    along = (joints[landmark] - joints[i == 0 ? 0 : landmark - 1]).normalized();
    if (i < 3) along = (along + (joints[landmark + 1] - joints[landmark]).normalized()).normalized();
    if (landmark <= 4) std::swap(side, other);
  }
  Eigen::Vector3d sideways = side - side.dot(along) * along;
  // Within about 17 deg of the finger's own direction the first choice says little sideways.
  if (sideways.norm() < 0.3) sideways = other - other.dot(along) * along;
  sideways.normalize();
  Eigen::Matrix3d frame;
  frame.row(0) = along;
  frame.row(1) = sideways.cross(along);
  frame.row(2) = sideways;
  return frame;
}

Eigen::Vector3d shared_error_shares(int landmark, const std::array<double, 5>& finger_curls_deg) {
  assert(landmark >= 0 && landmark < 21);
  const double finger_curl_deg = landmark == 0
                                     ? *std::max_element(finger_curls_deg.begin(), finger_curls_deg.end())
                                     : finger_curls_deg[(landmark - 1) / 4];
  const int kind = landmark <= 4 ? landmark : 5 + (landmark - 5) % 4;
  const int curl = (finger_curl_deg >= kCurlEdgesDeg[0]) + (finger_curl_deg >= kCurlEdgesDeg[1]);
  const auto& share = kShare[kind][curl];
  return kIndependenceScale * Eigen::Vector3d{share[0], share[1], share[2]};
}

Eigen::MatrixXd shared_error_covariance(const HandLandmarks3& joints,
                                        const std::array<double, 5>& finger_curls_deg) {
  const double palm = (joints[9] - joints[0]).norm();
  std::array<Eigen::Matrix3d, 21> frame;
  std::array<Eigen::Vector3d, 21> sd;
  for (int l = 0; l < 21; ++l) {
    frame[l] = landmark_frame(joints, l);
    sd[l] = palm * shared_error_shares(l, finger_curls_deg);
  }
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(63, 63);
  covariance.block<3, 3>(0, 0) = frame[0].transpose() * sd[0].cwiseAbs2().asDiagonal() * frame[0];
  for (int digit = 0; digit < 5; ++digit) {
    const auto& correlation = kCorrelation[digit == 0 ? 0 : 1];
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        const int a = 1 + 4 * digit + i, b = 1 + 4 * digit + j;
        Eigen::Vector3d product;
        for (int axis = 0; axis < 3; ++axis) product[axis] = correlation[axis][i][j] * sd[a][axis] * sd[b][axis];
        covariance.block<3, 3>(3 * a, 3 * b) = frame[a].transpose() * product.asDiagonal() * frame[b];
      }
    }
  }
  return covariance;
}

}  // namespace hs::handfit
