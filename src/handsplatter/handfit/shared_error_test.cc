#include "handsplatter/handfit/shared_error.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

namespace hs::handfit {
namespace {

// A flat right hand drawn by hand: the wrist at the origin, the palm in the x-y plane, the
// fingers along +y from MCPs on the line y = 90 mm (index at x = +20, middle at 0, small at
// x = -40), the index's PIP bent 90 deg towards -z (its middle phalanx and tip straight down),
// the thumb out along +x.
HandLandmarks3 drawn_hand() {
  HandLandmarks3 j;
  j[0] = {0, 0, 0};
  for (int l = 1; l <= 4; ++l) j[l] = {20.0 + 15 * l, 20, 0};
  const double xs[4] = {20, 0, -20, -40};
  for (int f = 0; f < 4; ++f) {
    for (int i = 0; i < 4; ++i) j[5 + 4 * f + i] = {xs[f], 90.0 + 30 * i, 0};
  }
  j[7] = {20, 120, -25};
  j[8] = {20, 120, -45};
  return j;
}

TEST(SharedError, TheFrameFollowsTheFinger) {
  const HandLandmarks3 j = drawn_hand();
  for (int l = 0; l < 21; ++l) {
    const Eigen::Matrix3d f = landmark_frame(j, l);
    EXPECT_TRUE((f * f.transpose()).isIdentity(1e-12)) << "landmark " << l;
  }
  // A straight middle finger's PIP: along +y, sideways the palm's axis (+x), across the normal.
  const Eigen::Matrix3d middle_pip = landmark_frame(j, 10);
  EXPECT_TRUE(middle_pip.row(0).transpose().isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_NEAR(std::abs(middle_pip(2, 0)), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(middle_pip(1, 2)), 1.0, 1e-12);
  // The bent index PIP: along the mean of +y and -z, across the other diagonal of that plane.
  const Eigen::Matrix3d index_pip = landmark_frame(j, 6);
  EXPECT_TRUE(index_pip.row(0).transpose().isApprox(Eigen::Vector3d(0, 1, -1).normalized(), 1e-12));
  EXPECT_NEAR(std::abs(index_pip.row(1).dot(Eigen::Vector3d(0, 1, 1).normalized())), 1.0, 1e-12);
  // Its tip hangs along -z, its last bone; the wrist looks at the middle MCP.
  EXPECT_TRUE(landmark_frame(j, 8).row(0).transpose().isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_TRUE(landmark_frame(j, 0).row(0).transpose().isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  // The thumb's sideways axis is the palm's normal; a thumb along that normal takes the palm's
  // lateral axis instead.
  EXPECT_NEAR(std::abs(landmark_frame(j, 2)(2, 2)), 1.0, 1e-12);
  HandLandmarks3 raised = j;
  for (int l = 2; l <= 4; ++l) raised[l] = {35, 20, 15.0 * (l - 1)};
  EXPECT_NEAR(std::abs(landmark_frame(raised, 3)(2, 0)), 1.0, 1e-12);
}

TEST(SharedError, TheCovarianceIsTheTableInTheFrameCorrelatedWithinADigit) {
  const HandLandmarks3 j = drawn_hand();
  const std::array<double, 5> curls = {20, 95, 10, 10, 200};
  const Eigen::MatrixXd c = shared_error_covariance(j, curls);
  ASSERT_EQ(c.rows(), 63);
  EXPECT_TRUE(c.isApprox(c.transpose(), 1e-14));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(c);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), -1e-6 * eigen.eigenvalues().maxCoeff());
  const double palm = 90;
  for (int l = 0; l < 21; ++l) {
    // Each landmark's own block: the SDs of its kind and curl class along its frame's axes.
    const Eigen::Matrix3d f = landmark_frame(j, l);
    const Eigen::Vector3d sd = palm * shared_error_shares(l, curls);
    const Eigen::Matrix3d expected = sd.cwiseAbs2().asDiagonal();
    EXPECT_TRUE((f * c.block<3, 3>(3 * l, 3 * l) * f.transpose()).isApprox(expected, 1e-12));
    for (int m = 0; m < 21; ++m) {
      const bool same_digit = l > 0 && m > 0 && (l - 1) / 4 == (m - 1) / 4;
      if (l != m && !same_digit) {
        EXPECT_TRUE((c.block<3, 3>(3 * l, 3 * m).isZero())) << l << " " << m;
      }
    }
  }
  // Neighbours on a finger go together across it: the middle DIP's and tip's errors across
  // correlate positively (and the block is nonzero at all).
  const Eigen::Matrix3d f11 = landmark_frame(j, 11), f12 = landmark_frame(j, 12);
  const double across = f11.row(1) * c.block<3, 3>(33, 36) * f12.row(1).transpose();
  EXPECT_GT(across, 0);
  // The curl class moves a landmark's size: the small finger's fist-curled tip against the
  // middle finger's straight one.
  EXPECT_GT(shared_error_shares(20, curls).norm(), shared_error_shares(12, curls).norm());
}

}  // namespace
}  // namespace hs::handfit
