// A generic articulated hand: the parameters of one pose and shape, and its forward kinematics
// to the 21 joint centres (MediaPipe's order) and to the points where MediaPipe's landmarks sit.
//
// Nothing here comes from the synthetic renderer's rig. The model is a kinematic tree:
// - the palm: free 3-D points for the wrist, the thumb's CMC and the four finger MCPs (a palm
//   seen in one frame need not be rigid against anything);
// - each finger: MCP flexion and abduction, PIP and DIP flexion about the same hinge axis (a
//   finger bends in one plane), and three phalanx lengths, joint centre to joint centre;
// - the thumb: a free metacarpal direction and length from the CMC, the MCP and IP hinges about
//   one axis perpendicular to the metacarpal (its turn about the metacarpal from the axis that
//   flexes the thumb straight toward the palm's centre is a parameter, the thumb's pronation),
//   two phalanx lengths;
// - for the silhouette term, every finger bone is a capsule: a radius per finger, tapering;
// - MediaPipe's landmarks are not the joint centres: a landmark may sit along the bone it lies
//   on, by a fraction of that bone's length shared by every finger (one offset each for the
//   finger MCP, PIP, DIP, thumb MCP and IP). The fit estimates them per subject.
//
// Angles follow goniometry/angles.h's anatomical definition, so the model's flexion parameters
// are (to within the palm's arch) the angles that definition reads from the joint centres:
// flexion turns a finger toward the palmar side (right-handed about bone x palmar normal), the
// thumb toward the palm's centre at zero pronation; 0 = straight, hyperextension < 0.
// Units: radians inside, world units for lengths (any: COLMAP's or millimetres).
//
// Templated on the scalar so that Ceres can differentiate it automatically.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "handsplatter/goniometry/hand_model.h"

namespace hs::handfit {

// Parameter block layouts (plain arrays, as Ceres takes them).
constexpr int kPalmSize = 18;    // wrist, thumb CMC, index/middle/ring/small MCP: xyz each
constexpr int kFingerSize = 7;   // abduction, MCP, PIP, DIP flexion; proximal, middle, distal length
constexpr int kThumbSize = 9;    // metacarpal direction xyz (unnormalised), pronation, MCP, IP
                                 // flexion; metacarpal, proximal, distal length
constexpr int kOffsetSize = 5;   // finger MCP, PIP, DIP, thumb MCP, IP landmark offsets
constexpr int kRadiusSize = 5;   // capsule radius of index..small's proximal phalanx, thumb's
constexpr int kNumFingers = 4;   // index..small (fingers 1..4)

enum PalmPoint { kWrist = 0, kCmc = 1, kIndexMcp = 2, kMiddleMcp = 3, kRingMcp = 4, kSmallMcp = 5 };
// MediaPipe's landmark of each palm point, in PalmPoint's order.
constexpr std::array<int, 6> kPalmLandmarks = {0, 1, 5, 9, 13, 17};
enum FingerParam { kAbduction = 0, kMcpFlexion, kPipFlexion, kDipFlexion, kProximal, kMiddle, kDistal };
enum ThumbParam { kDirX = 0, kDirY, kDirZ, kPronation, kThumbMcpFlexion, kIpFlexion,
                  kMetacarpal, kThumbProximal, kThumbDistal };
enum OffsetParam { kOffMcp = 0, kOffPip, kOffDip, kOffThumbMcp, kOffThumbIp };

struct HandParameters {
  std::array<double, kPalmSize> palm{};
  std::array<std::array<double, kFingerSize>, kNumFingers> fingers{};  // index..small
  std::array<double, kThumbSize> thumb{};
  std::array<double, kOffsetSize> offsets{};
  std::array<double, kRadiusSize> radii{};  // world units; the silhouette term's only use
};

// A bone's capsule radius relative to its finger's proximal one: fingers taper toward the tip
// (breadths at the PIP, DIP and nail after Pheasant & Haslegrave, Bodyspace, 3rd ed. 2006).
constexpr std::array<double, 3> kBoneTaper = {1.0, 0.88, 0.78};

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

template <typename T>
Vec3<T> palm_point(const T* palm, int point) {
  return Vec3<T>(palm[3 * point], palm[3 * point + 1], palm[3 * point + 2]);
}

// v turned by `angle` about the unit `axis`, right-handed (Rodrigues).
template <typename T>
Vec3<T> rotate_about(const Vec3<T>& v, const Vec3<T>& axis, const T& angle) {
  using std::cos;
  using std::sin;
  const T c = cos(angle), s = sin(angle);
  return v * c + axis.cross(v) * s + axis * (axis.dot(v) * (T(1) - c));
}

template <typename T>
Vec3<T> normalised(const Vec3<T>& v) {
  using std::sqrt;
  return v / sqrt(v.squaredNorm() + T(1e-300));
}

// (index MCP - wrist) x (small MCP - wrist): the palm plane's normal, as angles.cc defines it
// (out of the palm of a right hand, out of the back of a left one).
template <typename T>
Vec3<T> palm_plane_normal(const T* palm) {
  const Vec3<T> w = palm_point(palm, kWrist);
  return (palm_point(palm, kIndexMcp) - w).cross(palm_point(palm, kSmallMcp) - w);
}

// One finger's chain: joint centres MCP, PIP, DIP, tip, and where its MCP, PIP, DIP landmarks
// sit (the tip's landmark is the tip). `finger` 0..3 = index..small; `right` the subject's hand.
template <typename T>
struct FingerChain {
  std::array<Vec3<T>, 4> joints;     // MCP, PIP, DIP, tip
  std::array<Vec3<T>, 4> landmarks;  // MediaPipe's MCP, PIP, DIP, tip
};

template <typename T>
FingerChain<T> finger_chain(const T* palm, const T* finger, const T* offsets, int index, bool right) {
  const Vec3<T> n = normalised(palm_plane_normal(palm)) * T(right ? 1.0 : -1.0);  // palmar
  const Vec3<T> w = palm_point(palm, kWrist);
  const Vec3<T> m = palm_point(palm, kIndexMcp + index);
  const Vec3<T> metacarpal = normalised(Vec3<T>(m - w));
  const Vec3<T> u = rotate_about(metacarpal, n, finger[kAbduction]);
  const Vec3<T> axis = normalised(Vec3<T>(u.cross(n)));
  const Vec3<T> d1 = rotate_about(u, axis, finger[kMcpFlexion]);
  const Vec3<T> d2 = rotate_about(d1, axis, finger[kPipFlexion]);
  const Vec3<T> d3 = rotate_about(d2, axis, finger[kDipFlexion]);
  FingerChain<T> c;
  c.joints[0] = m;
  c.joints[1] = m + d1 * finger[kProximal];
  c.joints[2] = c.joints[1] + d2 * finger[kMiddle];
  c.joints[3] = c.joints[2] + d3 * finger[kDistal];
  c.landmarks[0] = m + d1 * (offsets[kOffMcp] * finger[kProximal]);
  c.landmarks[1] = c.joints[1] + d1 * (offsets[kOffPip] * finger[kProximal]);
  c.landmarks[2] = c.joints[2] + d2 * (offsets[kOffDip] * finger[kMiddle]);
  c.landmarks[3] = c.joints[3];
  return c;
}

// The thumb's chain: joint centres MCP, IP, tip and their landmarks (its CMC is a palm point).
template <typename T>
struct ThumbChain {
  std::array<Vec3<T>, 3> joints;
  std::array<Vec3<T>, 3> landmarks;
};

// The thumb's hinge at zero pronation, for metacarpal direction `d0` (unit): the axis about
// which the metacarpal turns straight toward the palm's centre (the mean of the wrist and the
// four MCPs), so positive flexion is what goniometry/angles.h reads as flexion.
template <typename T>
Vec3<T> thumb_reference_axis(const T* palm, const Vec3<T>& d0) {
  Vec3<T> centre = palm_point(palm, kWrist);
  for (int k = kIndexMcp; k <= kSmallMcp; ++k) centre += palm_point(palm, k);
  centre /= T(5);
  return normalised(Vec3<T>(d0.cross(Vec3<T>(centre - palm_point(palm, kCmc)))));
}

template <typename T>
ThumbChain<T> thumb_chain(const T* palm, const T* thumb, const T* offsets) {
  const Vec3<T> c = palm_point(palm, kCmc);
  const Vec3<T> d0 = normalised(Vec3<T>(thumb[kDirX], thumb[kDirY], thumb[kDirZ]));
  const Vec3<T> reference = thumb_reference_axis(palm, d0);
  const Vec3<T> axis = rotate_about(reference, d0, thumb[kPronation]);
  const Vec3<T> d1 = rotate_about(d0, axis, thumb[kThumbMcpFlexion]);
  const Vec3<T> d2 = rotate_about(d1, axis, thumb[kIpFlexion]);
  ThumbChain<T> t;
  t.joints[0] = c + d0 * thumb[kMetacarpal];
  t.joints[1] = t.joints[0] + d1 * thumb[kThumbProximal];
  t.joints[2] = t.joints[1] + d2 * thumb[kThumbDistal];
  t.landmarks[0] = t.joints[0] + d0 * (offsets[kOffThumbMcp] * thumb[kMetacarpal]);
  t.landmarks[1] = t.joints[1] + d1 * (offsets[kOffThumbIp] * thumb[kThumbProximal]);
  t.landmarks[2] = t.joints[2];
  return t;
}

// The 21 joint centres, or the 21 landmark positions the model predicts, in MediaPipe's order.
HandLandmarks3 joint_centres(const HandParameters& p, Handedness hand);
HandLandmarks3 predicted_landmarks(const HandParameters& p, Handedness hand);

// Parameters whose joint centres are `points` (21, MediaPipe's order, all finite, a
// non-degenerate palm) with zero offsets: lengths from consecutive points, flexion and
// abduction as the anatomical definition reads them. Exact for points that follow the model
// (planar fingers with the hinge on bone x palmar normal); otherwise the nearest such hand.
HandParameters parameters_from_points(const HandLandmarks3& points, Handedness hand);

}  // namespace hs::handfit
