// Joint angles from the 21 hand points, in degrees, 0 = straight.
//
// Two definitions, both reported by `measure`:
// - kPaper: the HandSplatter paper's (Chen et al., Methods): the unsigned angle between the two
//   consecutive bone vectors of the 21 points that meet at the joint. A finger's MCP uses the
//   wrist point as the proximal end, as MediaPipe's skeleton does.
// - kAnatomical: signed flexion, flexion positive, hyperextension negative (the neutral-zero
//   method). A finger joint is a hinge turning the finger toward the palmar side of the palm
//   plane (wrist, index MCP, small MCP): the angle is measured about the hinge axis, bone x
//   palmar normal (the metacarpal for the MCP, the proximal phalanx for PIP and DIP), so
//   abduction (the bend across it) is left out and a DIP stays positive in a fist, where the
//   middle phalanx points into the palm. A finger MCP's proximal
//   bone is the wrist -> MCP line, the only metacarpal direction the 21 points hold; measured
//   against the rig's true metacarpals it reads about 3 degrees low, consistently from full
//   extension to a fist (docs/ARCHITECTURE.md). The thumb flexes in its own plane, so its MCP and
//   IP angles are the full angle between the bones, signed by the turn about the palm's normal
//   (the pronated thumb's flexion axis lies near it).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "handsplatter/goniometry/hand_model.h"

namespace hs {

enum class AngleDefinition { kPaper, kAnatomical };
std::string_view angle_definition_name(AngleDefinition definition);  // "paper", "anatomical"
std::optional<AngleDefinition> angle_definition_from_name(std::string_view name);
HS_DESCRIBE_ENUM(AngleDefinition, angle_definition_name, angle_definition_from_name)

// Signed angle in degrees from proximal bone `u` to distal bone `v` about `hinge_axis`, both
// projected onto the plane orthogonal to it (components along the axis are ignored); positive
// for a right-handed turn about the axis. nullopt when the axis is zero or a bone is parallel to
// it.
std::optional<double> flexion_about_deg(const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                                        const Eigen::Vector3d& hinge_axis);

// Unit normal of the palm plane (wrist, index MCP, small MCP), pointing out of the palm.
// nullopt when the three points are collinear.
std::optional<Eigen::Vector3d> palmar_normal(const HandLandmarks3& points, Handedness hand);

// The widest angles a finger or thumb joint takes, with room for pathology and for measurement
// error: normal active motion (Eaton) is MCP 0/90 with up to 45 of hyperextension, PIP 0/100,
// DIP 0/80, thumb MCP 0/55, thumb IP 0/80, and hypermobile MCPs bend back to about 90. A number
// outside is a failed measurement (landmarks that disagree between views), not a finding.
constexpr double kMostHyperextensionDeg = -90.0;
constexpr double kMostFlexionDeg = 135.0;
bool within_joint_limits(double angle_deg);

// The joint's angle under `definition`; nullopt for degenerate geometry or joints the definition
// does not cover (thumb CMC, PIP/DIP of the thumb).
std::optional<double> joint_angle_deg(const HandLandmarks3& points, JointId joint,
                                      AngleDefinition definition, Handedness hand);

}  // namespace hs
