// Discrete density hill climbing (paper, Methods D), exactly as published.
//
// The hand cloud is normalised: centred on its centroid and scaled so that its extent along the
// first principal axis a is 1. Density rho_r(x) counts the cloud's points within r of x. A joint
// moves in steps of delta along one of K unit directions spanning the plane orthogonal to a (so
// it never slides along the finger), to the candidate of highest density, when that density is
// at least m and higher than at the joint's current position; it stops after `iterations` steps
// or when no candidate improves.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "handsplatter/core/describe.h"

namespace hs {

struct HillClimbOptions {
  double radius = 0.015;  // r, normalised units
  int iterations = 20;    // it
  double step = 0.001;    // delta, normalised units
  int directions = 16;    // K
  int min_density = 1;    // m
  void check() const;
};
HS_DESCRIBE(HillClimbOptions, radius, iterations, step, directions, min_density)

// The normalisation the paper works in: x_normalised = (x - centroid) / length.
struct HandFrame {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // first principal axis, unit
  double length = 1;                                 // extent of the cloud along axis
  Eigen::Vector3d to_normalised(const Eigen::Vector3d& x) const { return (x - centroid) / length; }
  Eigen::Vector3d to_world(const Eigen::Vector3d& n) const { return centroid + n * length; }
};

// Needs at least 3 points not all on a line; hs::Error otherwise.
HandFrame hand_frame(const std::vector<Eigen::Vector3f>& points);

// rho_r over a fixed cloud (normalised coordinates), on a k-d tree.
class DensityField {
 public:
  DensityField(const std::vector<Eigen::Vector3f>& points, const HandFrame& frame);
  ~DensityField();
  DensityField(const DensityField&) = delete;
  DensityField& operator=(const DensityField&) = delete;

  // Number of cloud points strictly within `radius` of `x` (normalised coordinates).
  int density(const Eigen::Vector3d& x_normalised, double radius) const;
  const HandFrame& frame() const { return frame_; }

 private:
  struct Index;
  HandFrame frame_;
  std::unique_ptr<Index> index_;
};

struct HillClimbResult {
  Eigen::Vector3d position;  // world coordinates
  int steps = 0;
  int density_start = 0;
  int density_end = 0;
};

HillClimbResult hill_climb(const DensityField& field, const Eigen::Vector3d& joint_in_world,
                           const HillClimbOptions& options);

// The reference the k-d tree is tested against: a linear scan.
int density_brute_force(const std::vector<Eigen::Vector3f>& points, const HandFrame& frame,
                        const Eigen::Vector3d& x_normalised, double radius);

}  // namespace hs
