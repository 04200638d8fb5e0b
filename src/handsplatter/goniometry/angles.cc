#include "handsplatter/goniometry/angles.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace hs {

namespace {
constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr double kTiny = 1e-12;

std::optional<double> unsigned_angle_deg(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  const double nu = u.norm();
  const double nv = v.norm();
  if (nu < kTiny || nv < kTiny) return std::nullopt;
  // atan2 of |u x v| and u.v keeps precision near 0 and 180 degrees, where acos does not.
  return std::atan2(u.cross(v).norm(), u.dot(v)) * kDegreesPerRadian;
}

// (index MCP - wrist) x (small MCP - wrist), unnormalised: the palm plane's normal, pointing out
// of the palm of a right hand and out of the back of a left one (mirror images).
Eigen::Vector3d wrist_plane_normal(const HandLandmarks3& p) {
  return (p[5] - p[0]).cross(p[17] - p[0]);
}

// The thumb's MCP (j = 2) or IP (j = 3): the full angle between its bones, positive when the
// distal bone turns toward the palm's side of the proximal bone (see angles.h). Only points and
// dot products: a mirrored hand, or the other hand, reads the same.
std::optional<double> thumb_flexion_deg(const HandLandmarks3& p, int j) {
  const Eigen::Vector3d proximal_bone = p[j] - p[j - 1], distal_bone = p[j + 1] - p[j];
  const std::optional<double> angle = unsigned_angle_deg(proximal_bone, distal_bone);
  if (!angle) return std::nullopt;
  const Eigen::Vector3d u = proximal_bone.normalized();
  const Eigen::Vector3d toward_palm = palm_centre(p) - p[j];
  const Eigen::Vector3d palm_side = toward_palm - toward_palm.dot(u) * u;
  if (palm_side.norm() < 1e-6 * toward_palm.norm()) return std::nullopt;
  return distal_bone.dot(palm_side) < 0 ? -*angle : *angle;
}
}  // namespace

Eigen::Vector3d palm_centre(const HandLandmarks3& p) {
  return (p[0] + p[5] + p[9] + p[13] + p[17]) / 5.0;
}

std::string_view angle_definition_name(AngleDefinition definition) {
  return definition == AngleDefinition::kPaper ? "paper" : "anatomical";
}

std::optional<AngleDefinition> angle_definition_from_name(std::string_view name) {
  if (name == "paper") return AngleDefinition::kPaper;
  if (name == "anatomical") return AngleDefinition::kAnatomical;
  return std::nullopt;
}

bool within_joint_limits(double angle_deg) {
  return angle_deg >= kMostHyperextensionDeg && angle_deg <= kMostFlexionDeg;
}

std::optional<double> flexion_about_deg(const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                                        const Eigen::Vector3d& hinge_axis) {
  if (hinge_axis.norm() < kTiny) return std::nullopt;
  const Eigen::Vector3d h = hinge_axis.normalized();
  const Eigen::Vector3d u_in_plane = u - u.dot(h) * h, v_in_plane = v - v.dot(h) * h;
  if (u_in_plane.norm() < kTiny || v_in_plane.norm() < kTiny) return std::nullopt;
  return std::atan2(u_in_plane.cross(v_in_plane).dot(h), u_in_plane.dot(v_in_plane)) * kDegreesPerRadian;
}

std::optional<Eigen::Vector3d> palmar_normal(const HandLandmarks3& p, Handedness hand) {
  const Eigen::Vector3d n = wrist_plane_normal(p);
  if (n.norm() < kTiny) return std::nullopt;
  return (hand == Handedness::kRight ? 1.0 : -1.0) * n.normalized();
}

std::optional<double> joint_angle_deg(const HandLandmarks3& p, JointId joint,
                                      AngleDefinition definition, Handedness hand) {
  if (joint.joint == Joint::kCMC) return std::nullopt;
  const std::optional<int> at = landmark_of(joint);
  if (!at) return std::nullopt;
  const int j = *at;
  const Eigen::Vector3d distal_bone = p[distal_landmark(j)] - p[j];
  const Eigen::Vector3d proximal_bone = p[j] - p[proximal_landmark(j)];
  if (definition == AngleDefinition::kPaper) return unsigned_angle_deg(proximal_bone, distal_bone);

  if (joint.finger == Finger::kThumb) return thumb_flexion_deg(p, j);
  const std::optional<Eigen::Vector3d> palmar = palmar_normal(p, hand);
  if (!palmar) return std::nullopt;
  // The hinge axis turns the finger toward the palm: metacarpal x palmar for the MCP. PIP and
  // DIP hinge on the proximal phalanx's axis, which follows an abducted finger (the metacarpal's
  // would not); it flips sign past 90 degrees of MCP flexion, so it is oriented by the MCP's.
  const int mcp = *landmark_of({joint.finger, Joint::kMCP});
  const Eigen::Vector3d mcp_axis = (p[mcp] - p[0]).cross(*palmar);
  if (j == mcp) return flexion_about_deg(proximal_bone, distal_bone, mcp_axis);
  Eigen::Vector3d axis = (p[mcp + 1] - p[mcp]).cross(*palmar);
  if (axis.norm() < 1e-6 * (p[mcp + 1] - p[mcp]).norm()) axis = mcp_axis;
  if (axis.dot(mcp_axis) < 0) axis = -axis;
  return flexion_about_deg(proximal_bone, distal_bone, axis);
}

}  // namespace hs
