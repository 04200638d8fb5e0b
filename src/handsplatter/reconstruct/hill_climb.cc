#include "handsplatter/reconstruct/hill_climb.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <nanoflann.hpp>
#include <numbers>

#include "handsplatter/core/error.h"

namespace hs {

void HillClimbOptions::check() const {
  if (!(radius > 0)) throw OptionError("the hill-climbing radius must be positive", &radius, "HillClimbOptions::radius");
  if (iterations < 0) throw OptionError("the iteration count must be >= 0", &iterations, "HillClimbOptions::iterations");
  if (!(step > 0)) throw OptionError("the step must be positive", &step, "HillClimbOptions::step");
  if (directions < 3) throw OptionError("at least 3 directions are needed", &directions, "HillClimbOptions::directions");
  if (min_density < 0) throw OptionError("the minimum density must be >= 0", &min_density, "HillClimbOptions::min_density");
}

HandFrame hand_frame(const std::vector<Eigen::Vector3f>& points) {
  if (points.size() < 3) throw Error("the hand cloud has fewer than 3 points", "hill climbing");
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p.cast<double>();
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = p.cast<double>() - centroid;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  HandFrame frame;
  frame.centroid = centroid;
  frame.axis = eigen.eigenvectors().col(2).normalized();  // eigenvalues ascend
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const auto& p : points) {
    const double t = (p.cast<double>() - centroid).dot(frame.axis);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  frame.length = hi - lo;
  if (!(frame.length > 0) || eigen.eigenvalues()(1) <= 1e-12 * eigen.eigenvalues()(2)) {
    throw Error("the hand cloud is degenerate (all points on a line)", "hill climbing");
  }
  return frame;
}

namespace {
// Counts instead of collecting: density queries need no indices.
struct CountWithin {
  double radius_squared;
  std::size_t count = 0;
  void init() { count = 0; }
  std::size_t size() const { return count; }
  bool full() const { return true; }
  bool addPoint(double distance_squared, std::size_t) {
    if (distance_squared < radius_squared) ++count;
    return true;
  }
  double worstDist() const { return radius_squared; }
};
}  // namespace

// The point cloud and its k-d tree are members' types of Index itself: Index has external
// linkage, so a type of an anonymous namespace may not be one of its fields.
struct DensityField::Index {
  struct CloudAdaptor {
    std::vector<Eigen::Vector3d> points;
    std::size_t kdtree_get_point_count() const { return points.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][dim]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                                   CloudAdaptor, 3, std::size_t>;
  CloudAdaptor cloud;
  Tree tree;
  explicit Index(CloudAdaptor c)
      : cloud(std::move(c)), tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
};

DensityField::DensityField(const std::vector<Eigen::Vector3f>& points, const HandFrame& frame)
    : frame_(frame) {
  Index::CloudAdaptor cloud;
  cloud.points.reserve(points.size());
  for (const auto& p : points) cloud.points.push_back(frame.to_normalised(p.cast<double>()));
  index_ = std::make_unique<Index>(std::move(cloud));
}

DensityField::~DensityField() = default;

int DensityField::density(const Eigen::Vector3d& x, double radius) const {
  CountWithin counter{radius * radius};
  index_->tree.findNeighbors(counter, x.data(), nanoflann::SearchParams());
  return static_cast<int>(counter.count);
}

int density_brute_force(const std::vector<Eigen::Vector3f>& points, const HandFrame& frame,
                        const Eigen::Vector3d& x, double radius) {
  int count = 0;
  for (const auto& p : points) {
    if ((frame.to_normalised(p.cast<double>()) - x).squaredNorm() < radius * radius) ++count;
  }
  return count;
}

HillClimbResult hill_climb(const DensityField& field, const Eigen::Vector3d& joint_in_world,
                           const HillClimbOptions& options) {
  options.check();
  const Eigen::Vector3d a = field.frame().axis;
  // Two unit vectors spanning the plane orthogonal to a.
  const Eigen::Vector3d helper =
      std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = a.cross(helper).normalized();
  const Eigen::Vector3d v = a.cross(u);
  std::vector<Eigen::Vector3d> directions;
  for (int k = 0; k < options.directions; ++k) {
    const double theta = 2 * std::numbers::pi * k / options.directions;
    directions.push_back(std::cos(theta) * u + std::sin(theta) * v);
  }

  const Eigen::Vector3d start = field.frame().to_normalised(joint_in_world);
  Eigen::Vector3d x = start;
  HillClimbResult result;
  int current = field.density(x, options.radius);
  result.density_start = current;
  for (int t = 0; t < options.iterations; ++t) {
    int best = -1;
    int best_density = -1;
    for (int k = 0; k < options.directions; ++k) {
      const int d = field.density(x + options.step * directions[k], options.radius);
      if (d > best_density) {  // ties keep the first direction: deterministic
        best_density = d;
        best = k;
      }
    }
    if (best_density < options.min_density || best_density <= current) break;
    x += options.step * directions[best];
    current = best_density;
    ++result.steps;
  }
  result.density_end = current;
  // Moving the world point by the normalised displacement leaves an unmoved joint bit-identical.
  result.position = joint_in_world + (x - start) * field.frame().length;
  return result;
}

}  // namespace hs
