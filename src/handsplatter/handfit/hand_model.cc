#include "handsplatter/handfit/hand_model.h"

#include <Eigen/Geometry>

#include "handsplatter/core/error.h"

namespace hs::handfit {

namespace {

double signed_angle(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const Eigen::Vector3d& axis) {
  return std::atan2(from.cross(to).dot(axis), from.dot(to));
}

Eigen::Vector3d in_plane(const Eigen::Vector3d& v, const Eigen::Vector3d& unit_normal) {
  return v - v.dot(unit_normal) * unit_normal;
}

template <bool kJoints>
HandLandmarks3 chain_points(const HandParameters& p, Handedness hand) {
  HandLandmarks3 out;
  out[0] = palm_point(p.palm.data(), kWrist);
  out[1] = palm_point(p.palm.data(), kCmc);
  const auto thumb = thumb_chain(p.palm.data(), p.thumb.data(), p.offsets.data());
  for (int k = 0; k < 3; ++k) out[2 + k] = kJoints ? thumb.joints[k] : thumb.landmarks[k];
  for (int f = 0; f < kNumFingers; ++f) {
    const auto chain = finger_chain(p.palm.data(), p.fingers[f].data(), p.offsets.data(), f,
                                    hand == Handedness::kRight);
    for (int k = 0; k < 4; ++k) out[5 + 4 * f + k] = kJoints ? chain.joints[k] : chain.landmarks[k];
  }
  return out;
}

}  // namespace

HandLandmarks3 joint_centres(const HandParameters& p, Handedness hand) {
  return chain_points<true>(p, hand);
}

HandLandmarks3 predicted_landmarks(const HandParameters& p, Handedness hand) {
  return chain_points<false>(p, hand);
}

HandParameters parameters_from_points(const HandLandmarks3& x, Handedness hand) {
  for (const auto& point : x) {
    if (!point.allFinite()) throw Error("a hand point is not finite", "hand model");
  }
  HandParameters p;
  for (int k = 0; k < 6; ++k) {
    for (int c = 0; c < 3; ++c) p.palm[3 * k + c] = x[kPalmLandmarks[k]][c];
  }
  const Eigen::Vector3d big_n = palm_plane_normal(p.palm.data());
  if (!(big_n.norm() > 1e-9 * (x[5] - x[0]).norm() * (x[17] - x[0]).norm())) {
    throw Error("the wrist and the index and small MCPs are collinear", "hand model");
  }
  const Eigen::Vector3d n = big_n.normalized() * (hand == Handedness::kRight ? 1.0 : -1.0);

  for (int f = 0; f < kNumFingers; ++f) {
    const int mcp = 5 + 4 * f;
    auto& q = p.fingers[f];
    const Eigen::Vector3d metacarpal = (x[mcp] - x[0]).normalized();
    const Eigen::Vector3d d1 = (x[mcp + 1] - x[mcp]).normalized();
    // Abduction turns the metacarpal's direction, in the palm plane, onto the proximal
    // phalanx's; past 90 degrees of MCP flexion the phalanx's shadow points backwards.
    const Eigen::Vector3d a = in_plane(metacarpal, n), b = in_plane(d1, n);
    const double side = a.dot(b) < 0 ? -1.0 : 1.0;
    q[kAbduction] = b.norm() < 1e-9 ? 0.0 : signed_angle(a, side * b, n);
    const Eigen::Vector3d u = rotate_about<double>(metacarpal, n, q[kAbduction]);
    const Eigen::Vector3d axis = u.cross(n).normalized();
    const Eigen::Vector3d d2 = (x[mcp + 2] - x[mcp + 1]).normalized();
    const Eigen::Vector3d d3 = (x[mcp + 3] - x[mcp + 2]).normalized();
    q[kMcpFlexion] = signed_angle(u, in_plane(d1, axis), axis);
    q[kPipFlexion] = signed_angle(in_plane(d1, axis), in_plane(d2, axis), axis);
    q[kDipFlexion] = signed_angle(in_plane(d2, axis), in_plane(d3, axis), axis);
    q[kProximal] = (x[mcp + 1] - x[mcp]).norm();
    q[kMiddle] = (x[mcp + 2] - x[mcp + 1]).norm();
    q[kDistal] = (x[mcp + 3] - x[mcp + 2]).norm();
  }

  auto& t = p.thumb;
  const Eigen::Vector3d d0 = (x[2] - x[1]).normalized();
  const Eigen::Vector3d d1 = (x[3] - x[2]).normalized();
  const Eigen::Vector3d d2 = (x[4] - x[3]).normalized();
  for (int c = 0; c < 3; ++c) t[kDirX + c] = d0[c];
  const Eigen::Vector3d reference = thumb_reference_axis<double>(p.palm.data(), d0);
  // The hinge is the bend's normal (the IP's when the MCP is straight), on the reference's side.
  Eigen::Vector3d axis = d0.cross(d1);
  if (axis.norm() < 1e-6) axis = d1.cross(d2);
  axis = axis.norm() < 1e-6 ? reference : axis.normalized();
  axis = in_plane(axis, d0).normalized();
  if (axis.dot(reference) < 0) axis = -axis;
  t[kPronation] = signed_angle(reference, axis, d0);
  t[kThumbMcpFlexion] = signed_angle(d0, in_plane(d1, axis), axis);
  t[kIpFlexion] = signed_angle(in_plane(d1, axis), in_plane(d2, axis), axis);
  t[kMetacarpal] = (x[2] - x[1]).norm();
  t[kThumbProximal] = (x[3] - x[2]).norm();
  t[kThumbDistal] = (x[4] - x[3]).norm();
  return p;
}

}  // namespace hs::handfit
