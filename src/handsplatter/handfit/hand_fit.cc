#include "handsplatter/handfit/hand_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "handsplatter/core/error.h"
#include "handsplatter/core/numeric.h"
#include "handsplatter/handfit/shared_error.h"
#include "handsplatter/handfit/silhouette.h"
#include "handsplatter/reconstruct/reprojection.h"

namespace hs::handfit {

void HandFitOptions::check() const {
  auto positive = [](double v, const char* what, const char* name) {
    if (!(v > 0)) throw UsageError(std::string("the hand fit's ") + what + " must be positive", name);
  };
  positive(loss_scale_sigmas, "loss scale", "loss_scale_sigmas");
  positive(offset_sigma, "offset prior", "offset_sigma");
  positive(length_ratio_sigma, "length-ratio prior", "length_ratio_sigma");
  positive(limit_sigma_deg, "joint-limit softness", "limit_sigma_deg");
  positive(max_interval_deg, "widest interval", "max_interval_deg");
  positive(mask_sigma_px, "outline SD", "mask_sigma_px");
  positive(outline_step_px, "outline spacing", "outline_step_px");
  positive(cloud_sigma, "cloud SD", "cloud_sigma");
  if (max_iterations < 1 || outline_points_per_view < 1 || cloud_points_per_finger < 1 || rounds < 1) {
    throw UsageError("the hand fit's iteration, round and point counts must be at least 1", "handfit");
  }
}

std::string_view verdict_name(Verdict verdict) {
  switch (verdict) {
    case Verdict::kOk: return "ok";
    case Verdict::kWide: return "wide";
    case Verdict::kFailed: return "failed";
  }
  return "?";
}

std::optional<AngleInterval> HandFitResult::interval(JointId joint, AngleDefinition definition) const {
  for (const auto& i : intervals) {
    if (i.joint == joint && i.definition == definition) return i;
  }
  return std::nullopt;
}

namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

// ---- priors from published anatomy -------------------------------------------------------

// Segment lengths between joint centres (the distal one to the fingertip) as fractions of hand
// length, from radiographs of 100 hands: Buchholz, Armstrong & Goldstein 1992, "Anthropometric
// data for describing the kinematics of the human hand", Ergonomics 35(3):261-273. Only their
// ratios are used, as weak priors (SD `length_ratio_sigma`, wider than the population spread of
// about 5-9% that Chatzioglou, Pinar & Govsa 2024, Anat Cell Biol 57:172, report for whole fingers).
struct SegmentRatios {
  double proximal, middle, distal;
};
constexpr std::array<SegmentRatios, kNumFingers> kFingerSegments = {{
    {0.245, 0.143, 0.097},  // index
    {0.266, 0.170, 0.108},  // middle
    {0.244, 0.165, 0.107},  // ring
    {0.204, 0.117, 0.093},  // small
}};
constexpr double kThumbProximalRatio = 0.196, kThumbDistalRatio = 0.158;

// Soft ranges of motion (degrees): normal active motion after Eaton (MCP 0/90 with up to 45 of
// hyperextension, PIP 0/100, DIP 0/80, thumb MCP 0/55, thumb IP 0/80 with 15 of hyperextension;
// C. Eaton, "Joint motion: normal values", Electronic Textbook of Hand Surgery), widened by the passive motion beyond it, so that the bounds
// only stop what a hand cannot do and never pull a measurable angle. Finger abduction: the
// widest spread between neighbouring fingers is about 17-32 degrees (Chatzioglou et al. 2024).
struct Range {
  double low, high;
};
constexpr Range kMcpRange{-45, 100}, kPipRange{-10, 110}, kDipRange{-30, 90};
constexpr Range kThumbMcpRange{-20, 65}, kThumbIpRange{-25, 90}, kAbductionRange{-35, 35};
// The thumb's hinge turns about its metacarpal with its pronation; centred on the hinge that
// flexes it straight toward the palm's centre (hand_model.h), and free within a wide spread.
constexpr double kPronationSigmaDeg = 60;

// How far (degrees) the fitted joint lies outside the widest range its parameters may take (for
// a finger MCP, its flexion or its abduction, whichever is farther); 0 inside.
double beyond_range_deg(const HandParameters& p, JointId joint) {
  auto outside_deg = [](double value_rad, Range r) {
    const double v = value_rad / kRadiansPerDegree;
    return std::max({0.0, r.low - v, v - r.high});
  };
  if (joint.finger == Finger::kThumb) {
    return joint.joint == Joint::kMCP ? outside_deg(p.thumb[kThumbMcpFlexion], kThumbMcpRange)
                                      : outside_deg(p.thumb[kIpFlexion], kThumbIpRange);
  }
  const auto& q = p.fingers[static_cast<int>(joint.finger) - 1];
  switch (joint.joint) {
    case Joint::kMCP:
      return std::max(outside_deg(q[kMcpFlexion], kMcpRange), outside_deg(q[kAbduction], kAbductionRange));
    case Joint::kPIP: return outside_deg(q[kPipFlexion], kPipRange);
    default: return outside_deg(q[kDipFlexion], kDipRange);
  }
}

// A palm whose small MCP lies within this many palm lengths (wrist to middle MCP) of the line
// from the wrist to the index MCP is no palm: MediaPipe's world landmarks of five real photos
// put it 0.42-0.63 from that line (goniometry/testdata), and a collapsed one leaves the palm's
// normal, and every finger's hinge with it, undefined.
constexpr double kLeastPalmWidth = 0.2;

std::optional<std::string> degenerate_palm(const HandParameters& p) {
  const Eigen::Vector3d w = palm_point(p.palm.data(), kWrist);
  const Eigen::Vector3d index = palm_point(p.palm.data(), kIndexMcp) - w;
  const Eigen::Vector3d small = palm_point(p.palm.data(), kSmallMcp) - w;
  const double length = (palm_point(p.palm.data(), kMiddleMcp) - w).norm();
  const double width = index.norm() > 0 ? index.normalized().cross(small).norm() : 0.0;
  if (length > 0 && width >= kLeastPalmWidth * length) return std::nullopt;
  char why[200];
  std::snprintf(why, sizeof why,
                "the fitted palm is degenerate (its small MCP lies %.2f palm lengths from the "
                "wrist-index line, a real palm's 0.4-0.6): the views do not show the palm",
                length > 0 ? width / length : 0.0);
  return std::string(why);
}

// ---- residuals ---------------------------------------------------------------------------

// A detection against a model point; false (the step is refused) once the point is behind the
// camera, which the kinematics can reach where a free point would not.
template <typename T>
bool landmark_residual(const NormalisedReprojection& ray, const Vec3<T>& world, T* r) {
  const Vec3<T> c = ray.in_camera(world);
  if (c.z() < T(kMinDepth)) return false;
  ray.residual_in_camera(c, r);
  return true;
}

struct PalmLandmarkCost {
  NormalisedReprojection ray;
  int point;
  template <typename T>
  bool operator()(const T* palm, T* r) const {
    return landmark_residual(ray, palm_point(palm, point), r);
  }
};

struct FingerLandmarkCost {
  NormalisedReprojection ray;
  int finger, slot;
  bool right;
  template <typename T>
  bool operator()(const T* palm, const T* chain, const T* offsets, T* r) const {
    return landmark_residual(ray, finger_chain(palm, chain, offsets, finger, right).landmarks[slot], r);
  }
};

struct ThumbLandmarkCost {
  NormalisedReprojection ray;
  int slot;
  template <typename T>
  bool operator()(const T* palm, const T* thumb, const T* offsets, T* r) const {
    return landmark_residual(ray, thumb_chain(palm, thumb, offsets).landmarks[slot], r);
  }
};

// A bone's ends and capsule radius: `finger` 0..3 = index..small, 4 = thumb; `bone` 0..2 from
// the proximal one (the thumb's 0 is its metacarpal, CMC to MCP).
template <typename T>
void bone_capsule(const T* palm, const T* chain, const T* offsets, const T* radii, int finger,
                  int bone, bool right, Vec3<T>& a, Vec3<T>& b, T& radius) {
  if (finger == 4) {
    const auto t = thumb_chain(palm, chain, offsets);
    a = bone == 0 ? palm_point(palm, kCmc) : t.joints[bone - 1];
    b = t.joints[bone];
  } else {
    const auto c = finger_chain(palm, chain, offsets, finger, right);
    a = c.joints[bone];
    b = c.joints[bone + 1];
  }
  radius = radii[finger] * T(kBoneTaper[bone]);
}

// An outline point against its bone's capsule edge, in units of the outline's SD: the distance
// from the point to the projected axis minus the projected radius (at the depth of the axis
// point nearest to it).
struct OutlineCost {
  NormalisedReprojection ray;  // the outline point; its weight is the outline's (1 / SD, share)
  int finger = 0, bone = 0;
  bool right = true;
  template <typename T>
  bool operator()(const T* palm, const T* chain, const T* offsets, const T* radii, T* r) const {
    Vec3<T> a, b;
    T radius;
    bone_capsule(palm, chain, offsets, radii, finger, bone, right, a, b, radius);
    const Vec3<T> ca = ray.in_camera(a), cb = ray.in_camera(b);
    if (ca.z() < T(kMinDepth) || cb.z() < T(kMinDepth)) return false;
    const Eigen::Matrix<T, 2, 1> pa(ca.x() / ca.z(), ca.y() / ca.z()), pb(cb.x() / cb.z(), cb.y() / cb.z());
    T along;
    const T d = distance_to_segment(Eigen::Matrix<T, 2, 1>(ray.normalised.cast<T>()), pa, pb, &along);
    const T depth = ca.z() + (cb.z() - ca.z()) * along;
    r[0] = T(ray.weight * ray.fx) * (d - radius / depth);
    return true;
  }
};

// A point of the hand cloud against its bone's capsule surface, in units of its SD.
struct CloudCost {
  Eigen::Vector3d point;
  double weight = 1;  // 1 / SD, times the point's share
  int finger = 0, bone = 0;
  bool right = true;
  template <typename T>
  bool operator()(const T* palm, const T* chain, const T* offsets, const T* radii, T* r) const {
    Vec3<T> a, b;
    T radius;
    bone_capsule(palm, chain, offsets, radii, finger, bone, right, a, b, radius);
    r[0] = T(weight) * (distance_to_segment(Vec3<T>(point.cast<T>()), a, b) - radius);
    return true;
  }
};

template <typename T>
T outside(const T& value, const Range& range_deg) {
  const T low(range_deg.low * kRadiansPerDegree), high(range_deg.high * kRadiansPerDegree);
  if (value > high) return value - high;
  if (value < low) return low - value;
  return T(0);
}

struct FingerPriorCost {
  int finger;
  double ratio_sigma, limit_sigma_rad;
  template <typename T>
  bool operator()(const T* q, T* r) const {
    using std::log;
    const SegmentRatios& s = kFingerSegments[finger];
    r[0] = (log(q[kMiddle] / q[kProximal]) - T(std::log(s.middle / s.proximal))) / T(ratio_sigma);
    r[1] = (log(q[kDistal] / q[kMiddle]) - T(std::log(s.distal / s.middle))) / T(ratio_sigma);
    r[2] = outside(q[kMcpFlexion], kMcpRange) / T(limit_sigma_rad);
    r[3] = outside(q[kPipFlexion], kPipRange) / T(limit_sigma_rad);
    r[4] = outside(q[kDipFlexion], kDipRange) / T(limit_sigma_rad);
    r[5] = outside(q[kAbduction], kAbductionRange) / T(limit_sigma_rad);
    return true;
  }
};

struct ThumbPriorCost {
  double ratio_sigma, limit_sigma_rad;
  template <typename T>
  bool operator()(const T* q, T* r) const {
    using std::log;
    using std::sqrt;
    r[0] = (log(q[kThumbDistal] / q[kThumbProximal]) -
            T(std::log(kThumbDistalRatio / kThumbProximalRatio))) / T(ratio_sigma);
    r[1] = outside(q[kThumbMcpFlexion], kThumbMcpRange) / T(limit_sigma_rad);
    r[2] = outside(q[kIpFlexion], kThumbIpRange) / T(limit_sigma_rad);
    r[3] = q[kPronation] / T(kPronationSigmaDeg * kRadiansPerDegree);
    // The direction is stored unnormalised; its length is no parameter of the hand.
    r[4] = (sqrt(q[kDirX] * q[kDirX] + q[kDirY] * q[kDirY] + q[kDirZ] * q[kDirZ]) - T(1)) / T(0.01);
    return true;
  }
};

// Finger breadth at the PIP is about 0.42-0.46 of the proximal phalanx's joint-to-joint length
// in adults (breadths: Pheasant & Haslegrave 2006; lengths: Buchholz et al. 1992), so a capsule
// radius of about 0.22 of it; loose, since girth varies more than length.
constexpr double kRadiusPerProximal = 0.22, kRadiusSigma = 0.25;

struct RadiusPriorCost {
  template <typename T>
  bool operator()(const T* radii, const T* index, const T* middle, const T* ring, const T* small,
                  const T* thumb, T* r) const {
    using std::log;
    const T* proximal[5] = {index + kProximal, middle + kProximal, ring + kProximal, small + kProximal,
                            thumb + kThumbProximal};
    for (int f = 0; f < 5; ++f) {
      r[f] = (log(radii[f] / *proximal[f]) - T(std::log(kRadiusPerProximal))) / T(kRadiusSigma);
    }
    return true;
  }
};

struct OffsetPriorCost {
  double sigma;
  template <typename T>
  bool operator()(const T* d, T* r) const {
    for (int k = 0; k < kOffsetSize; ++k) r[k] = d[k] / T(sigma);
    return true;
  }
};

// ---- start -------------------------------------------------------------------------------

// The start's missing finger points continue their chain straight on with the published
// segment ratios; the palm's six must be there.
std::optional<HandLandmarks3> complete_start(const std::array<std::optional<Eigen::Vector3d>, 21>& start,
                                             std::string& failure) {
  for (int l : kPalmLandmarks) {
    if (!start[l]) {
      failure = std::string(landmark_name(l)) + " could not be triangulated";
      return std::nullopt;
    }
  }
  HandLandmarks3 x;
  for (int l = 0; l < 21; ++l) x[l] = start[l].value_or(Eigen::Vector3d::Zero());
  const double palm = (x[9] - x[0]).norm();
  auto extend = [&](std::array<int, 5> chain, std::array<double, 3> lengths) {
    for (int k = 2; k < 5; ++k) {
      if (start[chain[k]]) continue;
      const Eigen::Vector3d dir = (x[chain[k - 1]] - x[chain[k - 2]]).normalized();
      x[chain[k]] = x[chain[k - 1]] + lengths[k - 2] * palm * dir;
    }
  };
  // A palm (wrist to middle MCP) is about 0.45 of a hand length in Buchholz et al.'s terms.
  const double per_hand = 1 / 0.45;
  for (int f = 0; f < kNumFingers; ++f) {
    const int m = 5 + 4 * f;
    const auto& s = kFingerSegments[f];
    extend({0, m, m + 1, m + 2, m + 3}, {s.proximal * per_hand, s.middle * per_hand, s.distal * per_hand});
  }
  extend({0, 1, 2, 3, 4}, {0.25 * per_hand, kThumbProximalRatio * per_hand, kThumbDistalRatio * per_hand});
  return x;
}

// ---- packing -----------------------------------------------------------------------------

constexpr int kNumParameters = kPalmSize + kNumFingers * kFingerSize + kThumbSize + kOffsetSize;

Eigen::VectorXd pack(const HandParameters& p) {
  Eigen::VectorXd v(kNumParameters);
  int i = 0;
  for (double x : p.palm) v[i++] = x;
  for (const auto& f : p.fingers) {
    for (double x : f) v[i++] = x;
  }
  for (double x : p.thumb) v[i++] = x;
  for (double x : p.offsets) v[i++] = x;
  return v;
}

HandParameters unpack(const Eigen::VectorXd& v) {
  HandParameters p;
  int i = 0;
  for (double& x : p.palm) x = v[i++];
  for (auto& f : p.fingers) {
    for (double& x : f) x = v[i++];
  }
  for (double& x : p.thumb) x = v[i++];
  for (double& x : p.offsets) x = v[i++];
  return p;
}

// Every measured joint's angle under both definitions (NaN where undefined), in one order.
Eigen::VectorXd angles_of_joints(const HandLandmarks3& joints, Handedness hand) {
  const auto& measured = measured_joints();
  Eigen::VectorXd out(2 * measured.size());
  for (std::size_t j = 0; j < measured.size(); ++j) {
    for (int d = 0; d < 2; ++d) {
      const auto angle = joint_angle_deg(joints, measured[j],
                                         d == 0 ? AngleDefinition::kAnatomical : AngleDefinition::kPaper, hand);
      out[2 * j + d] = angle.value_or(std::nan(""));
    }
  }
  return out;
}

Eigen::VectorXd angles_of(const HandParameters& p, Handedness hand) {
  return angles_of_joints(joint_centres(p, hand), hand);
}

// Each angle's variance from the landmark error every view shares (shared_error.h): correlated
// offsets of the joint centres, through each angle's gradient by central differences. `angles`
// are angles_of_joints(joints), whose anatomical rows give each finger's curl.
Eigen::VectorXd shared_error_variance(const HandLandmarks3& joints, const Eigen::VectorXd& angles,
                                      Handedness hand) {
  const auto& measured = measured_joints();
  std::array<double, 5> curl{};  // thumb..small
  for (std::size_t j = 0; j < measured.size(); ++j) {
    if (std::isfinite(angles[2 * j])) curl[static_cast<int>(measured[j].finger)] += angles[2 * j];
  }
  const double h = 1e-4 * (joints[9] - joints[0]).norm();
  Eigen::MatrixXd slope(angles.size(), 63);
  for (int l = 0; l < 21; ++l) {
    for (int axis = 0; axis < 3; ++axis) {
      HandLandmarks3 plus = joints, minus = joints;
      plus[l][axis] += h;
      minus[l][axis] -= h;
      slope.col(3 * l + axis) = (angles_of_joints(plus, hand) - angles_of_joints(minus, hand)) / (2 * h);
    }
  }
  // The table's correlations are rounded, so a product may come out a hair below zero.
  return (slope * shared_error_covariance(joints, curl)).cwiseProduct(slope).rowwise().sum().cwiseMax(0.0);
}

// The hand's capsules as the surface terms assign points to them: the bones (finger 0..4,
// bone 0..2), then the palm (from the wrist to each MCP and along the knuckles) and the forearm
// beyond the wrist (finger -1).
struct Capsule {
  Eigen::Vector3d a, b;
  double radius;
  int finger, bone;
};

// Points nearest the palm, the forearm or the thumb's metacarpal (the thenar eminence is palm)
// take no residual.
bool takes_residual(const Capsule& c) { return c.finger >= 0 && !(c.finger == 4 && c.bone == 0); }

std::vector<Capsule> hand_capsules(const HandParameters& p, bool right) {
  std::vector<Capsule> capsules;
  for (int finger = 0; finger < 5; ++finger) {
    const double* chain = finger == 4 ? p.thumb.data() : p.fingers[finger].data();
    for (int bone = 0; bone < 3; ++bone) {
      Capsule c;
      bone_capsule(p.palm.data(), chain, p.offsets.data(), p.radii.data(), finger, bone, right, c.a, c.b, c.radius);
      c.finger = finger;
      c.bone = bone;
      capsules.push_back(c);
    }
  }
  const Eigen::Vector3d w = palm_point(p.palm.data(), kWrist);
  const double palm_radius = 1.3 * p.radii[1];
  for (int k = kIndexMcp; k <= kSmallMcp; ++k) capsules.push_back({w, palm_point(p.palm.data(), k), palm_radius, -1, 0});
  capsules.push_back({palm_point(p.palm.data(), kIndexMcp), palm_point(p.palm.data(), kSmallMcp), palm_radius, -1, 0});
  const Eigen::Vector3d m = palm_point(p.palm.data(), kMiddleMcp);
  capsules.push_back({w, w - 1.5 * (m - w),
                      0.4 * (palm_point(p.palm.data(), kIndexMcp) - palm_point(p.palm.data(), kSmallMcp)).norm(), -1, 0});
  return capsules;
}

// A point assigned to the finger bone whose capsule surface is nearest.
template <int N>
struct Assignment {
  Eigen::Matrix<double, N, 1> point;
  int finger, bone;
};

// The outline points of one view assigned to the finger bones whose projected capsule edge is
// nearest; points nearer the palm (the hull of its projected points, widened by a finger's
// radius) or the forearm, or far from every bone, are left out.
std::vector<Assignment<2>> assign_outline(const std::vector<Eigen::Vector2d>& outline,
                                          const PosedCamera& view, const HandParameters& p,
                                          bool right) {
  const double f = view.camera.fx();
  auto project = [&](const Eigen::Vector3d& x, double& depth) {
    const Eigen::Vector3d c = view.cam_from_world * x;
    depth = c.z();
    return Eigen::Vector2d(view.camera.img_from_cam(c));
  };
  struct Projected {
    Eigen::Vector2d a, b;
    double radius_px;
    const Capsule* capsule;
  };
  const std::vector<Capsule> capsules = hand_capsules(p, right);
  std::vector<Projected> bones;
  for (const Capsule& c : capsules) {
    if (c.finger < 0) continue;  // the palm and forearm are judged in the image, below
    double za, zb;
    const Eigen::Vector2d pa = project(c.a, za), pb = project(c.b, zb);
    if (za < kMinDepth || zb < kMinDepth) return {};
    bones.push_back({pa, pb, f * c.radius / (0.5 * (za + zb)), &c});
  }
  std::vector<cv::Point2f> palm_points;
  double depth;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector2d q = project(palm_point(p.palm.data(), k), depth);
    palm_points.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(palm_points, hull);
  const double palm_margin = bones[3].radius_px;  // the middle finger's proximal capsule
  const Eigen::Vector3d w = palm_point(p.palm.data(), kWrist);
  const Eigen::Vector3d m = palm_point(p.palm.data(), kMiddleMcp);
  double zw, ze;
  const Eigen::Vector2d wrist = project(w, zw), elbow = project(w - 1.5 * (m - w), ze);
  const double forearm_px = f * 0.4 * (palm_point(p.palm.data(), kIndexMcp) -
                                       palm_point(p.palm.data(), kSmallMcp)).norm() / std::max(zw, kMinDepth);
  std::vector<Assignment<2>> out;
  for (const Eigen::Vector2d& q : outline) {
    double best = std::numeric_limits<double>::infinity();
    const Projected* nearest = nullptr;
    for (const auto& c : bones) {
      const double d = std::abs(distance_to_segment(q, c.a, c.b) - c.radius_px);
      if (d < best) best = d, nearest = &c;
    }
    if (!takes_residual(*nearest->capsule)) continue;
    const double inside_palm = cv::pointPolygonTest(hull, cv::Point2f(static_cast<float>(q.x()), static_cast<float>(q.y())), true);
    const double palm = std::max(0.0, -inside_palm - palm_margin);
    const double forearm = std::max(0.0, distance_to_segment(q, wrist, elbow) - forearm_px);
    if (palm <= best || forearm <= best) continue;
    if (best > 2 * nearest->radius_px) continue;  // background or another object's edge
    out.push_back({q, nearest->capsule->finger, nearest->capsule->bone});
  }
  return out;
}

// The cloud's points assigned to the finger bones whose capsule surface is nearest in 3-D; points
// nearest a capsule that takes no residual, or far from every bone, are left out.
std::vector<Assignment<3>> assign_cloud(const std::vector<Eigen::Vector3f>& cloud,
                                        const HandParameters& p, bool right) {
  const std::vector<Capsule> capsules = hand_capsules(p, right);
  std::vector<Assignment<3>> out;
  for (const Eigen::Vector3f& pf : cloud) {
    if (!pf.allFinite()) continue;
    const Eigen::Vector3d x = pf.cast<double>();
    double best = std::numeric_limits<double>::infinity();
    const Capsule* nearest = nullptr;
    for (const auto& c : capsules) {
      const double d = std::abs(distance_to_segment(x, c.a, c.b) - c.radius);
      if (d < best) best = d, nearest = &c;
    }
    if (!takes_residual(*nearest) || best > 2 * nearest->radius) continue;
    out.push_back({x, nearest->finger, nearest->bone});
  }
  return out;
}

// A surface residual (OutlineCost or CloudCost) of a finger bone, on that finger's or the thumb's
// parameter blocks.
template <typename Cost>
ceres::CostFunction* surface_cost(Cost* cost) {
  if (cost->finger == 4) {
    return new ceres::AutoDiffCostFunction<Cost, 1, kPalmSize, kThumbSize, kOffsetSize, kRadiusSize>(cost);
  }
  return new ceres::AutoDiffCostFunction<Cost, 1, kPalmSize, kFingerSize, kOffsetSize, kRadiusSize>(cost);
}

}  // namespace

HandFitResult fit_hand(const std::vector<PosedCamera>& views,
                       const std::array<std::vector<LandmarkObservation>, 21>& observations,
                       const std::vector<cv::Mat>& masks,
                       const std::vector<Eigen::Vector3f>& cloud,
                       const std::array<std::optional<Eigen::Vector3d>, 21>& start,
                       Handedness hand, const HandFitOptions& options) {
  options.check();
  if (!masks.empty() && masks.size() != views.size()) {
    throw Error("one mask slot per view is needed (" + std::to_string(masks.size()) + " for " +
                    std::to_string(views.size()) + " views)",
                "hand fit");
  }
  HandFitResult result;
  const auto first = complete_start(start, result.failure);
  if (!first) return result;
  HandParameters p = parameters_from_points(*first, hand);
  for (int f = 0; f < kNumFingers; ++f) p.radii[f] = kRadiusPerProximal * p.fingers[f][kProximal];
  p.radii[4] = kRadiusPerProximal * p.thumb[kThumbProximal];
  const bool right = hand == Handedness::kRight;
  const bool use_masks = options.use_masks && !masks.empty();
  const bool use_cloud = options.use_cloud && !cloud.empty();
  const bool surfaces = use_masks || use_cloud;

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.enable_fast_removal = true;
  ceres::Problem problem(problem_options);
  // One loss for every landmark, rescaled as the residuals' spread is re-estimated.
  // The problem owns it once a residual uses it; until then (an error, or no detections) we do.
  auto loss_owner = std::make_unique<ceres::LossFunctionWrapper>(new ceres::CauchyLoss(1.0),
                                                                 ceres::TAKE_OWNERSHIP);
  ceres::LossFunctionWrapper* loss = loss_owner.get();
  double* palm = p.palm.data();
  double* thumb = p.thumb.data();
  double* offsets = p.offsets.data();
  double* radii = p.radii.data();
  // In pack()'s order, the radii last (they move no joint).
  std::vector<double*> blocks = {palm};
  for (auto& f : p.fingers) blocks.push_back(f.data());
  blocks.push_back(thumb);
  blocks.push_back(offsets);
  if (surfaces) blocks.push_back(radii);
  for (double* b : blocks) {
    const int size = b == palm     ? kPalmSize
                     : b == thumb   ? kThumbSize
                     : b == offsets ? kOffsetSize
                     : b == radii   ? kRadiusSize
                                    : kFingerSize;
    problem.AddParameterBlock(b, size);
  }

  std::vector<ceres::ResidualBlockId> landmark_blocks;
  std::vector<bool> block_detected;  // per landmark block: its view's hand came from the detector
  for (int l = 0; l < 21; ++l) {
    for (const auto& o : observations[l]) {
      if (o.view < 0 || o.view >= static_cast<int>(views.size())) {
        throw Error("landmark observation refers to view " + std::to_string(o.view) +
                        ", which does not exist",
                    "hand fit");
      }
      const PosedCamera& view = views[o.view];
      const auto ray = NormalisedReprojection::of(view, o);
      ceres::ResidualBlockId id;
      const Finger finger = finger_of_landmark(l);
      if (l == 0 || l == 1) {
        id = problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PalmLandmarkCost, 2, kPalmSize>(
                                          new PalmLandmarkCost{ray, l == 0 ? kWrist : kCmc}),
                                      loss, palm);
      } else if (finger == Finger::kThumb) {
        id = problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<ThumbLandmarkCost, 2, kPalmSize, kThumbSize, kOffsetSize>(
                new ThumbLandmarkCost{ray, l - 2}),
            loss, palm, thumb, offsets);
      } else {
        const int f = static_cast<int>(finger) - 1;
        id = problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<FingerLandmarkCost, 2, kPalmSize, kFingerSize, kOffsetSize>(
                new FingerLandmarkCost{ray, f, (l - 5) % 4, right}),
            loss, palm, p.fingers[f].data(), offsets);
      }
      landmark_blocks.push_back(id);
      block_detected.push_back(o.detected);
      loss_owner.release();
    }
  }
  result.observations = static_cast<int>(landmark_blocks.size());
  if (result.observations < 2 * 21) {
    result.failure = "too few landmark detections (" + std::to_string(result.observations) + ")";
    return result;
  }
  // The landmark residuals' spread (pixels): median distance over 1.1774, the median of a 2-D
  // Gaussian error's length in units of its per-axis SD. nullopt when a landmark is behind a
  // camera.
  auto landmark_spread = [&]() -> std::optional<double> {
    double cost = 0;
    ceres::Problem::EvaluateOptions eval;
    eval.residual_blocks = landmark_blocks;
    eval.apply_loss_function = false;
    std::vector<double> r;
    if (!problem.Evaluate(eval, &cost, &r, nullptr, nullptr) || !std::isfinite(cost)) return std::nullopt;
    std::vector<double> lengths;
    for (std::size_t i = 0; i + 1 < r.size(); i += 2) lengths.push_back(std::hypot(r[i], r[i + 1]));
    // No detector places a landmark better than about a pixel; exact synthetic data would
    // otherwise shrink the loss to nothing and call every residual an outlier.
    return std::max(median(lengths) / 1.1774, 1.0);
  };
  std::optional<double> spread = landmark_spread();
  if (!spread) {
    result.failure = "the start puts a landmark behind a camera";
    return result;
  }

  const double limit_sigma = options.limit_sigma_deg * kRadiansPerDegree;
  const double palm_length = ((*first)[9] - (*first)[0]).norm();
  for (int f = 0; f < kNumFingers; ++f) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FingerPriorCost, 6, kFingerSize>(
                                 new FingerPriorCost{f, options.length_ratio_sigma, limit_sigma}),
                             nullptr, p.fingers[f].data());
    for (int k : {kProximal, kMiddle, kDistal}) {
      problem.SetParameterLowerBound(p.fingers[f].data(), k, 0.02 * palm_length);
    }
  }
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ThumbPriorCost, 5, kThumbSize>(
                               new ThumbPriorCost{options.length_ratio_sigma, limit_sigma}),
                           nullptr, thumb);
  for (int k : {kMetacarpal, kThumbProximal, kThumbDistal}) {
    problem.SetParameterLowerBound(thumb, k, 0.02 * palm_length);
  }
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<OffsetPriorCost, kOffsetSize, kOffsetSize>(
                               new OffsetPriorCost{options.offset_sigma}),
                           nullptr, offsets);
  if (!options.estimate_offsets) problem.SetParameterBlockConstant(offsets);
  std::vector<std::vector<Eigen::Vector2d>> outlines(views.size());
  if (surfaces) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<RadiusPriorCost, kRadiusSize, kRadiusSize, kFingerSize, kFingerSize,
                                        kFingerSize, kFingerSize, kThumbSize>(new RadiusPriorCost),
        nullptr, radii, p.fingers[0].data(), p.fingers[1].data(), p.fingers[2].data(),
        p.fingers[3].data(), thumb);
    for (int k = 0; k < kRadiusSize; ++k) problem.SetParameterLowerBound(radii, k, 0.01 * palm_length);
  }
  if (use_masks) {
    for (std::size_t v = 0; v < views.size(); ++v) outlines[v] = outline_points(masks[v], options.outline_step_px);
  }
  // The outline's and the cloud's residuals, re-assigned to bones from the current hand each round.
  std::vector<ceres::ResidualBlockId> surface_blocks;
  auto add_surface = [&](ceres::CostFunction* function, int finger) {
    double* chain = finger == 4 ? thumb : p.fingers[finger].data();
    surface_blocks.push_back(problem.AddResidualBlock(function, new ceres::CauchyLoss(2.0), palm, chain, offsets, radii));
  };
  auto assign_surfaces = [&]() {
    for (auto id : surface_blocks) problem.RemoveResidualBlock(id);
    surface_blocks.clear();
    for (std::size_t v = 0; v < views.size(); ++v) {
      const auto assigned = assign_outline(outlines[v], views[v], p, right);
      if (assigned.empty()) continue;
      const double share = std::min(1.0, static_cast<double>(options.outline_points_per_view) / assigned.size());
      const double weight = std::sqrt(share) / options.mask_sigma_px;
      for (const auto& a : assigned) {
        const NormalisedReprojection ray{views[v].cam_from_world.rotation.toRotationMatrix(),
                                         views[v].cam_from_world.translation,
                                         views[v].camera.cam_from_img(a.point), views[v].camera.fx(),
                                         views[v].camera.fy(), weight};
        add_surface(surface_cost(new OutlineCost{ray, a.finger, a.bone, right}), a.finger);
      }
    }
    result.outline_points = static_cast<int>(surface_blocks.size());
    if (!use_cloud) return;
    const auto assigned = assign_cloud(cloud, p, right);
    std::array<int, 5> per_finger{};
    for (const auto& a : assigned) ++per_finger[a.finger];
    for (const auto& a : assigned) {
      const double share = std::min(1.0, static_cast<double>(options.cloud_points_per_finger) / per_finger[a.finger]);
      const double weight = std::sqrt(share) / (options.cloud_sigma * palm_length);
      add_surface(surface_cost(new CloudCost{a.point, weight, a.finger, a.bone, right}), a.finger);
    }
    result.cloud_points = static_cast<int>(assigned.size());
  };

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = 1;
  solver.function_tolerance = 1e-10;
  solver.logging_type = ceres::SILENT;
  double loss_scale = 0;
  const int rounds = std::max(2, surfaces ? options.rounds : 0);
  for (int round = 0; round < rounds; ++round) {
    if (surfaces) assign_surfaces();
    if (round > 0) spread = landmark_spread();
    if (!spread) {
      result.failure = "the fit put a landmark behind a camera";
      return result;
    }
    loss_scale = options.loss_scale_sigmas * *spread;
    loss->Reset(new ceres::CauchyLoss(loss_scale), ceres::TAKE_OWNERSHIP);
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    result.iterations += static_cast<int>(summary.iterations.size());
    if (!summary.IsSolutionUsable()) {
      result.failure = "the fit did not converge (" + summary.message + ")";
      return result;
    }
  }

  if (const auto why = degenerate_palm(p)) {
    result.failure = *why;
    return result;
  }

  // Covariance: the landmark residuals without their loss, each weighted as the Cauchy loss
  // weighs it at the solution and scaled by their robust spread; the priors as they are.
  // Detections of recovered views move the fit but add no certainty (hand_fit.h, Intervals).
  ceres::Problem::EvaluateOptions eval;
  eval.parameter_blocks = blocks;
  eval.residual_blocks = landmark_blocks;
  eval.apply_loss_function = false;
  std::vector<double> r;
  ceres::CRSMatrix crs;
  problem.Evaluate(eval, nullptr, &r, nullptr, &crs);
  auto dense = [](const ceres::CRSMatrix& m) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m.num_rows, m.num_cols);
    for (int row = 0; row < m.num_rows; ++row) {
      for (int k = m.rows[row]; k < m.rows[row + 1]; ++k) d(row, m.cols[k]) = m.values[k];
    }
    return d;
  };
  const Eigen::MatrixXd j_landmarks = dense(crs);
  const double c2 = loss_scale * loss_scale;
  Eigen::VectorXd weight(r.size());
  double weighted_sq = 0, weight_sum = 0;
  for (std::size_t i = 0; i < r.size() / 2; ++i) {
    const double s = r[2 * i] * r[2 * i] + r[2 * i + 1] * r[2 * i + 1];
    if (s > c2) ++result.outliers;
    const double w = block_detected[i] ? 1 / (1 + s / c2) : 0.0;
    weight[2 * i] = weight[2 * i + 1] = w;
    weighted_sq += w * s;
    weight_sum += 2 * w;
  }
  const int fitted_parameters = kNumParameters - (options.estimate_offsets ? 0 : kOffsetSize);
  const double dof = std::max(1.0, weight_sum - fitted_parameters);
  result.landmark_sigma_px = std::sqrt(weighted_sq / dof);
  const double sigma2 = std::max(result.landmark_sigma_px * result.landmark_sigma_px, 1e-12);

  // The outline's and the cloud's residuals take no part (hand_fit.h, Intervals); the priors
  // as they are.
  Eigen::MatrixXd information = j_landmarks.transpose() * weight.asDiagonal() * j_landmarks / sigma2;
  std::vector<ceres::ResidualBlockId> all, priors;
  problem.GetResidualBlocks(&all);
  for (auto id : all) {
    if (std::find(landmark_blocks.begin(), landmark_blocks.end(), id) == landmark_blocks.end() &&
        std::find(surface_blocks.begin(), surface_blocks.end(), id) == surface_blocks.end()) {
      priors.push_back(id);
    }
  }
  eval.residual_blocks = priors;
  problem.Evaluate(eval, nullptr, nullptr, nullptr, &crs);
  const Eigen::MatrixXd j_priors = dense(crs);
  information += j_priors.transpose() * j_priors;
  // The free parameters: pack()'s order without the offsets when they are held, then the radii.
  std::vector<int> free_columns;
  for (int k = 0; k < static_cast<int>(information.cols()); ++k) {
    const bool offset = k >= kNumParameters - kOffsetSize && k < kNumParameters;
    if (!offset || options.estimate_offsets) free_columns.push_back(k);
  }
  const int free = static_cast<int>(free_columns.size());
  const Eigen::MatrixXd free_information = information(free_columns, free_columns);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(free_information);
  const double floor = 1e-12 * eigen.eigenvalues().cwiseAbs().maxCoeff();
  Eigen::VectorXd inverse_values = eigen.eigenvalues();
  std::vector<int> unconstrained;  // directions the views and priors leave free
  for (int k = 0; k < inverse_values.size(); ++k) {
    if (!(inverse_values[k] > floor)) unconstrained.push_back(k);
    inverse_values[k] = inverse_values[k] > floor ? 1 / inverse_values[k] : 0;
  }
  const Eigen::MatrixXd covariance =
      eigen.eigenvectors() * inverse_values.asDiagonal() * eigen.eigenvectors().transpose();

  // Each angle's gradient by central differences through the definition's own code.
  const Eigen::VectorXd x = pack(p);
  const Eigen::VectorXd angles = angles_of(p, hand);
  Eigen::MatrixXd gradient = Eigen::MatrixXd::Zero(angles.size(), free);
  for (int i = 0; i < free; ++i) {
    const int k = free_columns[i];
    if (k >= kNumParameters) continue;  // a radius moves no joint
    const double h = 1e-6 * std::max(1.0, std::abs(x[k]));
    Eigen::VectorXd plus = x, minus = x;
    plus[k] += h;
    minus[k] -= h;
    gradient.col(i) = (angles_of(unpack(plus), hand) - angles_of(unpack(minus), hand)) / (2 * h);
  }
  const HandLandmarks3 joints = joint_centres(p, hand);
  const Eigen::VectorXd shared = options.shared_error ? shared_error_variance(joints, angles, hand)
                                                      : Eigen::VectorXd::Zero(angles.size());
  const auto& measured = measured_joints();
  for (std::size_t j = 0; j < measured.size(); ++j) {
    for (int d = 0; d < 2; ++d) {
      const int row = static_cast<int>(2 * j + d);
      if (!std::isfinite(angles[row]) || !gradient.row(row).allFinite()) continue;
      const double variance = gradient.row(row) * covariance * gradient.row(row).transpose();
      const double sd_views = std::sqrt(std::max(0.0, variance));
      const double sd_shared = std::sqrt(shared[row]);
      const double sd = std::hypot(sd_views, sd_shared);
      // A pseudo-inverse gives a direction nothing constrains zero variance: an angle that moves
      // along one is not known at all, not known exactly.
      double free_motion = 0;
      for (int k : unconstrained) free_motion += std::pow(gradient.row(row).dot(eigen.eigenvectors().col(k)), 2);
      AngleInterval interval{.joint = measured[j],
                             .definition = d == 0 ? AngleDefinition::kAnatomical : AngleDefinition::kPaper,
                             .angle_deg = angles[row],
                             .low_deg = angles[row] - 1.96 * sd,
                             .high_deg = angles[row] + 1.96 * sd,
                             .sd_views_deg = sd_views,
                             .sd_shared_deg = sd_shared,
                             .verdict = Verdict::kFailed,
                             .why = {}};
      const double overshoot = beyond_range_deg(p, measured[j]);
      char why[160];
      if (free_motion > 1e-8 * gradient.row(row).squaredNorm()) {
        interval.why = "not determined by the views (the fit's covariance leaves it free)";
      } else if (!(sd_views > 0) || !std::isfinite(sd)) {
        interval.why = "the fit's covariance failed (a zero or undefined interval)";
      } else if (overshoot > 3 * options.limit_sigma_deg) {
        std::snprintf(why, sizeof why,
                      "the fit bent it %.0f deg past what the joint can do (the views disagree)",
                      overshoot);
        interval.why = why;
      } else if (2 * 1.96 * sd > options.max_interval_deg) {
        interval.verdict = Verdict::kWide;
        std::snprintf(why, sizeof why,
                      "95%% interval of %.1f deg is wider than %.1f deg (views %.1f, shared %.1f deg SD)",
                      2 * 1.96 * sd, options.max_interval_deg, sd_views, sd_shared);
        interval.why = why;
      } else {
        interval.verdict = Verdict::kOk;
      }
      result.intervals.push_back(interval);
    }
  }
  result.parameters = p;
  result.joints = joints;
  result.landmarks = predicted_landmarks(p, hand);
  for (int l = 0; l < 21; ++l) {
    std::vector<double> errors;
    for (const auto& o : observations[l]) errors.push_back(reprojection_error_px(views[o.view], result.landmarks[l], o.pixel));
    result.median_error_px[l] = errors.empty() ? 0.0 : median(errors);
  }
  result.fitted = true;
  return result;
}

}  // namespace hs::handfit
