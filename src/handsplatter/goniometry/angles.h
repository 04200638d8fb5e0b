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
//   extension to a fist (docs/ARCHITECTURE.md).
// - The thumb's MCP and IP (kAnatomical): the thumb is pronated against the fingers and flexes
//   across the palm toward the small finger's base, so its angle is the full angle between the
//   two bones (CMC -> MCP and MCP -> IP at the MCP; MCP -> IP and IP -> tip at the IP), signed by
//   anatomy alone: positive (flexion) when the distal bone turns toward the palm, i.e. has a
//   positive component along the direction from the joint to the palm's centre (the mean of the
//   wrist and the four finger MCPs) made perpendicular to the proximal bone; negative when it
//   turns away (hyperextension). This is what a goniometer on the thumb's dorsal surface reads
//   in the neutral-zero method (American Academy of Orthopaedic Surgeons, Joint Motion: Method
//   of Measuring and Recording, 1965; Norkin & White, Measurement of Joint Motion, 5th ed.
//   2016: thumb MCP flexion 0-50, IP flexion 0-80, the distal phalanx moving toward the palm).
//   It needs no palm normal, so a left hand, a right hand and mirrored coordinates read alike,
//   and no convention of any hand model's bind pose.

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

// The mean of the wrist and the four finger MCPs: the point the thumb flexes toward.
Eigen::Vector3d palm_centre(const HandLandmarks3& points);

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
