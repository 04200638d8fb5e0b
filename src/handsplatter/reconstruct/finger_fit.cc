#include "handsplatter/reconstruct/finger_fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "handsplatter/core/error.h"

namespace hs {

void FingerFitOptions::check() const {
  if (!(search_radius > 0))
    throw UsageError("the finger-fit search radius must be positive", "finger fit");
  if (!(prior_sigma > 0))
    throw UsageError("the finger-fit prior sigma must be positive", "finger fit");
  if (!(huber > 0)) throw UsageError("the finger-fit Huber scale must be positive", "finger fit");
  if (min_points_per_bone < 1) {
    throw UsageError("the finger-fit minimum points per bone must be at least 1", "finger fit");
  }
  if (max_iterations < 1)
    throw UsageError("the finger-fit iteration count must be at least 1", "finger fit");
}

namespace {

constexpr int kFingers = 5;
constexpr int kJoints = 4;  // per chain: thumb CMC, MCP, IP, tip; fingers MCP, PIP, DIP, tip
constexpr int kBones = kJoints - 1;
constexpr int kRounds = 4;  // assignment rounds; the assignment settles after 2-3 in the tests

// Palm lengths. A finger is ~0.1 thick in radius; the bounds only stop a bone with a one-sided
// view from swelling into a flat sheet or shrinking onto its points.
constexpr double kRadiusStart = 0.1;
constexpr double kRadiusMin = 0.03;
constexpr double kRadiusMax = 0.25;
// Weak: half a finger radius. A 180-degree view still fixes the radius; this only decides when
// a bone sees too little of its circumference to say.
constexpr double kRadiusSigma = 0.05;

// Landmark index of joint j of chain f (thumb 1-4, index 5-8, ..., small 17-20).
int landmark_of(int finger, int joint) { return 1 + 4 * finger + joint; }

// The thumb's CMC anchors its metacarpal; the cloud cannot place a joint buried in the thenar.
bool joint_is_fixed(int finger, int joint) { return finger == 0 && joint == 0; }

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

// What the far joint b of a capsule is: the end of its axis, or (the fingertip landmark) the end
// of its skin, one radius beyond the axis.
enum class FarEnd { kAxis, kSkin };

// Signed distance from p to a capsule with axis a-b and radius r.
template <class T>
T capsule_distance(const Vec3<T>& p, const Vec3<T>& a, Vec3<T> b, const T& r, FarEnd far_end) {
  if (far_end == FarEnd::kSkin) {
    const Vec3<T> d = b - a;
    const T length = sqrt(d.squaredNorm() + T(1e-18));
    b -= d * (r / length);
  }
  const Vec3<T> ab = b - a;
  T t = (p - a).dot(ab) / (ab.squaredNorm() + T(1e-18));
  if (t < T(0)) t = T(0);
  if (t > T(1)) t = T(1);
  // The epsilon keeps the derivative finite for a point exactly on the axis.
  return sqrt((p - a - t * ab).squaredNorm() + T(1e-18)) - r;
}

// In units of the Huber scale, which doubles as the skin's noise sigma: a point then weighs as a
// measurement of that accuracy against the joint priors.
struct PointResidual {
  Eigen::Vector3d p;
  FarEnd far_end;
  double scale;
  template <class T>
  bool operator()(const T* a, const T* b, const T* r, T* residual) const {
    residual[0] = capsule_distance<T>(p.cast<T>(), Vec3<T>(a[0], a[1], a[2]),
                                      Vec3<T>(b[0], b[1], b[2]), r[0], far_end) /
                  T(scale);
    return true;
  }
};

struct Prior {
  Eigen::Vector3d target;
  double sigma;
  template <class T>
  bool operator()(const T* x, T* residual) const {
    for (int k = 0; k < 3; ++k) residual[k] = (x[k] - T(target[k])) / T(sigma);
    return true;
  }
};

struct ScalarPrior {
  double target;
  double sigma;
  template <class T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = (x[0] - T(target)) / T(sigma);
    return true;
  }
};

double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b) {
  return capsule_distance<double>(p, a, b, 0.0, FarEnd::kAxis);
}

FarEnd far_end(int bone) { return bone == kBones - 1 ? FarEnd::kSkin : FarEnd::kAxis; }

struct Chain {
  std::array<Eigen::Vector3d, kJoints> joints;
  std::array<double, kBones> radii;

  double bone_distance(const Eigen::Vector3d& p, int bone) const {
    return capsule_distance<double>(p, joints[bone], joints[bone + 1], radii[bone], far_end(bone));
  }
  // The skin is the union of the capsules: its signed distance is the smallest one.
  int nearest_bone(const Eigen::Vector3d& p, double* distance) const {
    int best = 0;
    *distance = std::numeric_limits<double>::infinity();
    for (int b = 0; b < kBones; ++b) {
      const double d = bone_distance(p, b);
      if (d < *distance) {
        *distance = d;
        best = b;
      }
    }
    return best;
  }
};

double distance_to_polyline(const Eigen::Vector3d& p,
                            const std::array<Eigen::Vector3d, kJoints>& j) {
  double d = std::numeric_limits<double>::infinity();
  for (int b = 0; b < kBones; ++b) d = std::min(d, distance_to_segment(p, j[b], j[b + 1]));
  return d;
}

// Refits one chain in place (normalised coordinates); fills the report.
void fit_chain(int finger, const std::vector<Eigen::Vector3d>& points,
               const std::array<Eigen::Vector3d, kJoints>& landmarks,
               const FingerFitOptions& options, Chain* chain, FingerFitReport* report) {
  std::vector<int> bone_of(points.size());
  const auto assign = [&]() {
    std::array<int, kBones> counts{};
    double squares = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      double d = 0;
      bone_of[i] = chain->nearest_bone(points[i], &d);
      ++counts[bone_of[i]];
      squares += d * d;
    }
    report->rms = points.empty() ? 0 : std::sqrt(squares / static_cast<double>(points.size()));
    return counts;
  };

  const std::array<int, kBones> counts = assign();
  for (int b = 0; b < kBones; ++b) {
    if (counts[b] < options.min_points_per_bone) {
      report->why = "bone " + std::to_string(b + 1) + " of the chain has " +
                    std::to_string(counts[b]) + " cloud points, fewer than " +
                    std::to_string(options.min_points_per_bone);
      return;
    }
  }

  for (int round = 0; round < kRounds; ++round) {
    ceres::Problem problem;
    for (int j = 0; j < kJoints; ++j) {
      problem.AddParameterBlock(chain->joints[j].data(), 3);
      if (joint_is_fixed(finger, j)) {
        problem.SetParameterBlockConstant(chain->joints[j].data());
      } else {
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Prior, 3, 3>(
                                     new Prior{landmarks[j], options.prior_sigma}),
                                 nullptr, chain->joints[j].data());
      }
    }
    for (int b = 0; b < kBones; ++b) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ScalarPrior, 1, 1>(
                                   new ScalarPrior{kRadiusStart, kRadiusSigma}),
                               nullptr, &chain->radii[b]);
      problem.SetParameterLowerBound(&chain->radii[b], 0, kRadiusMin);
      problem.SetParameterUpperBound(&chain->radii[b], 0, kRadiusMax);
    }
    ceres::LossFunction* loss = new ceres::HuberLoss(1.0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const int b = bone_of[i];
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PointResidual, 1, 3, 3, 1>(
                                   new PointResidual{points[i], far_end(b), options.huber}),
                               loss, chain->joints[b].data(), chain->joints[b + 1].data(),
                               &chain->radii[b]);
    }
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.max_num_iterations = options.max_iterations;
    solver.num_threads = 1;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    if (summary.termination_type == ceres::FAILURE) {
      report->why = "the solver failed: " + summary.message;
      return;
    }
    assign();
  }
  report->fitted = true;
}

}  // namespace

std::array<Eigen::Vector3d, 21> fit_finger_chains(const std::vector<Eigen::Vector3f>& cloud,
                                                  const std::array<Eigen::Vector3d, 21>& landmarks,
                                                  const FingerFitOptions& options,
                                                  std::array<FingerFitReport, 5>* reports) {
  options.check();
  double extent = 0;
  for (const auto& l : landmarks) {
    if (!l.allFinite()) throw Error("a landmark is not finite", "finger fit");
    extent = std::max(extent, (l - landmarks[0]).norm());
  }
  const double palm = (landmarks[9] - landmarks[0]).norm();
  if (!(palm > 1e-6 * extent))
    throw Error("the palm length (landmarks 0 to 9) is ~0", "finger fit");

  // Work in palm lengths from the wrist so that every tolerance is scale-free.
  const auto to_palm = [&](const Eigen::Vector3d& x) {
    return Eigen::Vector3d((x - landmarks[0]) / palm);
  };
  std::array<std::array<Eigen::Vector3d, kJoints>, kFingers> chains;
  for (int f = 0; f < kFingers; ++f) {
    for (int j = 0; j < kJoints; ++j) chains[f][j] = to_palm(landmarks[landmark_of(f, j)]);
  }
  // The wrist-to-knuckle segments stand for the palm, so palm skin is claimed by none of the
  // chains.
  std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, kFingers> palm_rays;
  for (int f = 0; f < kFingers; ++f) palm_rays[f] = {Eigen::Vector3d::Zero(), chains[f][0]};

  std::array<std::vector<Eigen::Vector3d>, kFingers> owned;
  for (const auto& q : cloud) {
    if (!q.allFinite()) continue;
    const Eigen::Vector3d p = to_palm(q.cast<double>());
    int best = -1;
    double best_distance = options.search_radius;
    for (int f = 0; f < kFingers; ++f) {
      const double d = distance_to_polyline(p, chains[f]);
      if (d < best_distance) {
        best_distance = d;
        best = f;
      }
    }
    if (best < 0) continue;
    bool palm_closer = false;
    for (const auto& [a, b] : palm_rays)
      palm_closer = palm_closer || distance_to_segment(p, a, b) < best_distance;
    if (!palm_closer) owned[best].push_back(p);
  }

  std::array<Eigen::Vector3d, 21> out = landmarks;
  for (int f = 0; f < kFingers; ++f) {
    FingerFitReport report;
    report.points = static_cast<int>(owned[f].size());
    Chain chain;
    chain.joints = chains[f];
    chain.radii.fill(kRadiusStart);
    fit_chain(f, owned[f], chains[f], options, &chain, &report);
    if (report.fitted) {
      for (int j = 0; j < kJoints; ++j) {
        if (!joint_is_fixed(f, j)) out[landmark_of(f, j)] = landmarks[0] + palm * chain.joints[j];
      }
    }
    if (reports) (*reports)[f] = report;
  }
  return out;
}

}  // namespace hs
