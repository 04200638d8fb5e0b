#include "handsplatter/reconstruct/finger_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

// Units are millimetres: a hand with a palm ~80 long; the fit itself only sees palm lengths.
constexpr double kDegree = std::numbers::pi / 180;

double angle_deg(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v)) / kDegree;
}

// One chain of three capsules. axis[3] is where the last capsule's axis ends; the fingertip
// (what MediaPipe's tip landmark means) lies one radius beyond it, on the skin.
struct TrueFinger {
  std::array<Eigen::Vector3d, 4> axis;
  std::array<double, 3> radii;
  bool buried_base = true;  // the first capsule's near cap is inside the palm, never seen
  Eigen::Vector3d dir(int bone) const { return (axis[bone + 1] - axis[bone]).normalized(); }
  Eigen::Vector3d tip() const { return axis[3] + radii[2] * dir(2); }
  std::array<Eigen::Vector3d, 4> joints() const { return {axis[0], axis[1], axis[2], tip()}; }
};

// Bends start_dir about bend_axis by each angle in turn (flexion, degrees).
TrueFinger make_finger(const Eigen::Vector3d& base, const Eigen::Vector3d& start_dir,
                       const Eigen::Vector3d& bend_axis, const std::array<double, 3>& lengths,
                       const std::array<double, 3>& bends, const std::array<double, 3>& radii) {
  TrueFinger f;
  f.radii = radii;
  f.axis[0] = base;
  Eigen::Vector3d d = start_dir.normalized();
  for (int b = 0; b < 3; ++b) {
    d = Eigen::AngleAxisd(bends[b] * kDegree, bend_axis.normalized()) * d;
    f.axis[b + 1] = f.axis[b] + lengths[b] * d;
  }
  return f;
}

double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - a - t * ab).norm();
}

struct Palm {  // a slab between the knuckles and the wrist, palmar and dorsal faces only
  double half_width = 36, length = 72, half_thickness = 9;
  bool contains(const Eigen::Vector3d& p) const {
    return std::abs(p.x()) < half_width && p.y() > 0 && p.y() < length &&
           std::abs(p.z()) < half_thickness;
  }
};

struct Hand {
  std::array<TrueFinger, 5> fingers;  // thumb first
  std::array<bool, 5> sampled{};      // whose skin the cloud holds
  bool with_palm = false;
  Palm palm;
  Eigen::Vector3d wrist = Eigen::Vector3d::Zero();

  bool inside(const Eigen::Vector3d& p, int skip_finger, int skip_bone) const {
    if (with_palm && palm.contains(p)) return true;
    for (int f = 0; f < 5; ++f) {
      for (int b = 0; b < 3; ++b) {
        if (f == skip_finger && b == skip_bone) continue;
        const auto& fi = fingers[f];
        if (segment_distance(p, fi.axis[b], fi.axis[b + 1]) < fi.radii[b] - 1e-6) return true;
      }
    }
    return false;
  }
};

// Thumb on the radial (-x) side; the four fingers side by side along +y, their proximal capsules
// touching (radius 9, 18 apart), flexing toward the palm (-z) by different amounts.
Hand make_hand() {
  Hand h;
  const Eigen::Vector3d bend = Eigen::Vector3d::UnitX();
  const std::array<double, 4> x = {-27, -9, 9, 27};
  const std::array<double, 4> y = {75, 80, 77, 72};
  const std::array<std::array<double, 3>, 4> lengths = {
      {{45, 27, 18}, {50, 30, 19}, {47, 29, 18}, {38, 22, 16}}};
  const std::array<std::array<double, 3>, 4> bends = {
      {{15, 40, 20}, {10, 30, 15}, {20, 50, 25}, {5, 25, 12}}};
  for (int f = 0; f < 4; ++f) {
    h.fingers[f + 1] = make_finger({x[f], y[f], 0}, Eigen::Vector3d::UnitY(), bend, lengths[f],
                                   bends[f], {9, 8, 7});
  }
  const Eigen::Vector3d thumb_dir = Eigen::Vector3d(-0.6, 1, -0.5).normalized();
  const Eigen::Vector3d thumb_bend = thumb_dir.cross(Eigen::Vector3d(0.3, 0, 1)).normalized();
  h.fingers[0] =
      make_finger({-34, 12, -8}, thumb_dir, thumb_bend, {40, 30, 20}, {0, 20, 25}, {11, 10, 9});
  return h;
}

// Every finger's skin and the palm's.
Hand whole_hand() {
  Hand h = make_hand();
  h.sampled.fill(true);
  h.with_palm = true;
  return h;
}

// Cameras on a 180-degree-plus arc: skin facing away from `hidden` (the ulnar side) is missing.
std::vector<Eigen::Vector3f> sample_cloud(const Hand& h, double density, double noise,
                                          unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> gauss(0, 1);
  const Eigen::Vector3d hidden = Eigen::Vector3d::UnitX();
  const auto visible = [&](const Eigen::Vector3d& n) { return n.dot(hidden) < 0.3; };
  std::vector<Eigen::Vector3f> cloud;
  const auto add = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d jitter{gauss(rng), gauss(rng), gauss(rng)};
    cloud.push_back((p + noise * jitter).cast<float>());
  };
  const auto random_unit = [&]() {
    return Eigen::Vector3d{gauss(rng), gauss(rng), gauss(rng)}.normalized();
  };
  for (int f = 0; f < 5; ++f) {
    if (!h.sampled[f]) continue;
    const TrueFinger& fi = h.fingers[f];
    for (int b = 0; b < 3; ++b) {
      const Eigen::Vector3d a = fi.axis[b], c = fi.axis[b + 1], d = fi.dir(b);
      const double r = fi.radii[b], length = (c - a).norm();
      const int side = static_cast<int>(density * 2 * std::numbers::pi * r * length);
      for (int i = 0; i < side; ++i) {
        Eigen::Vector3d n = random_unit();
        n = (n - n.dot(d) * d).normalized();
        const Eigen::Vector3d p = a + uniform(rng) * length * d + r * n;
        if (visible(n) && !h.inside(p, f, b)) add(p);
      }
      const int caps = static_cast<int>(density * 4 * std::numbers::pi * r * r);
      for (int i = 0; i < caps; ++i) {
        const Eigen::Vector3d n = random_unit();
        const bool near_cap = n.dot(d) < 0;
        if (near_cap && b == 0 && fi.buried_base) continue;
        const Eigen::Vector3d p = (near_cap ? a : c) + r * n;
        if (visible(n) && !h.inside(p, f, b)) add(p);
      }
    }
  }
  if (h.with_palm) {
    const Palm& pm = h.palm;
    const int face = static_cast<int>(density * 2 * pm.half_width * pm.length);
    for (int i = 0; i < 2 * face; ++i) {
      const double z = i % 2 ? pm.half_thickness : -pm.half_thickness;
      const Eigen::Vector3d p((2 * uniform(rng) - 1) * pm.half_width, uniform(rng) * pm.length, z);
      if (!h.inside(p, -1, -1)) add(p);
    }
  }
  return cloud;
}

// MediaPipe's habits: the MCP ~1 cm distal, the next joints 3 mm proximal along the bone into
// them, the tip 2 mm short, all with ~1.7 mm (3-D) of noise. The thumb's CMC is only noisy.
std::array<Eigen::Vector3d, 21> mediapipe_like(const Hand& h, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1.0);
  const auto noise = [&]() { return Eigen::Vector3d{gauss(rng), gauss(rng), gauss(rng)}; };
  std::array<Eigen::Vector3d, 21> lm;
  lm[0] = h.wrist + noise();
  for (int f = 0; f < 5; ++f) {
    const TrueFinger& fi = h.fingers[f];
    const auto j = fi.joints();
    const int base = 1 + 4 * f;
    lm[base] = j[0] + (f == 0 ? 0.0 : 10.0) * fi.dir(0) + noise();
    lm[base + 1] = j[1] - 3 * fi.dir(0) + noise();
    lm[base + 2] = j[2] - 3 * fi.dir(1) + noise();
    lm[base + 3] = j[3] - 2 * fi.dir(2) + noise();
  }
  return lm;
}

struct AngleErrors {
  std::array<double, 2> fitted,
      landmarks;  // the chain's two distal joints (PIP, DIP; thumb MCP, IP)
};

// Angles between consecutive bones of finger f's chain, against the truth.
AngleErrors angle_errors(const Hand& h, int f, const std::array<Eigen::Vector3d, 21>& fitted,
                         const std::array<Eigen::Vector3d, 21>& lm) {
  const auto angles = [&](const auto& j) {
    return std::array<double, 2>{angle_deg(j[1] - j[0], j[2] - j[1]),
                                 angle_deg(j[2] - j[1], j[3] - j[2])};
  };
  const int base = 1 + 4 * f;
  const auto truth = angles(h.fingers[f].joints());
  const auto of = [&](const std::array<Eigen::Vector3d, 21>& p) {
    return angles(std::array<Eigen::Vector3d, 4>{p[base], p[base + 1], p[base + 2], p[base + 3]});
  };
  const auto fa = of(fitted), la = of(lm);
  AngleErrors e;
  for (int k = 0; k < 2; ++k) {
    e.fitted[k] = std::abs(fa[k] - truth[k]);
    e.landmarks[k] = std::abs(la[k] - truth[k]);
  }
  return e;
}

// The numbers behind the tolerances, for whoever tunes the fit.
void print_errors(const char* what, const Hand& h, int f,
                  const std::array<Eigen::Vector3d, 21>& fitted,
                  const std::array<Eigen::Vector3d, 21>& lm) {
  const AngleErrors e = angle_errors(h, f, fitted, lm);
  const auto truth = h.fingers[f].joints();
  std::printf(
      "%s, finger %d: angle error fitted %.2f %.2f deg, landmarks %.2f %.2f deg; joint error "
      "fitted",
      what, f, e.fitted[0], e.fitted[1], e.landmarks[0], e.landmarks[1]);
  for (int j = 0; j < 4; ++j) std::printf(" %.2f", (fitted[1 + 4 * f + j] - truth[j]).norm());
  std::printf(" mm, landmarks");
  for (int j = 0; j < 4; ++j) std::printf(" %.2f", (lm[1 + 4 * f + j] - truth[j]).norm());
  // The MCP (thumb: CMC) angle against the wrist-to-knuckle line, which no test bounds: the fit
  // cannot see where along the bone the buried knuckle is.
  const int b = 1 + 4 * f;
  const double truth_base = angle_deg(truth[0] - h.wrist, truth[1] - truth[0]);
  const auto base_error = [&](const std::array<Eigen::Vector3d, 21>& p) {
    return std::abs(angle_deg(p[b] - p[0], p[b + 1] - p[b]) - truth_base);
  };
  std::printf(" mm, base angle error fitted %.2f, landmarks %.2f deg\n", base_error(fitted),
              base_error(lm));
}

// Several draws of skin and landmark noise: one draw's landmark error can be small by luck.
TEST(FingerFit, BentFingerAnglesComeFromTheSurface) {
  Hand h = make_hand();
  h.sampled[1] = true;  // the index finger alone: PIP 40, DIP 20 degrees
  double worst_landmark = 0, fitted_sum = 0, landmark_sum = 0;
  for (unsigned seed = 0; seed < 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto cloud = sample_cloud(h, 0.15, 0.3, 11 + 10 * seed);
    const auto lm = mediapipe_like(h, 12 + 10 * seed);
    std::array<FingerFitReport, 5> reports;
    const auto fitted = fit_finger_chains(cloud, lm, {}, &reports);
    ASSERT_TRUE(reports[1].fitted) << reports[1].why;
    EXPECT_GT(reports[1].points, 300);
    EXPECT_LT(reports[1].rms,
              0.006);  // palm lengths (~0.5 mm); the skin noise is 0.3 mm along the normal
    for (int f : {0, 2, 3, 4}) EXPECT_FALSE(reports[f].fitted) << f;

    print_errors("index alone", h, 1, fitted, lm);
    const AngleErrors e = angle_errors(h, 1, fitted, lm);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT(e.fitted[k], 2.0) << "joint " << k;
      worst_landmark = std::max(worst_landmark, e.landmarks[k]);
      fitted_sum += e.fitted[k];
      landmark_sum += e.landmarks[k];
    }
    const auto truth = h.fingers[1].joints();
    for (int j = 1; j < 4; ++j) {
      EXPECT_LT((fitted[5 + j] - truth[j]).norm(), 1.5) << "joint " << j;
    }
    // The buried MCP may slide along the bone (the skin does not say where), but must sit on its
    // axis.
    const Eigen::Vector3d d = h.fingers[1].dir(0);
    const Eigen::Vector3d off = fitted[5] - truth[0];
    EXPECT_LT((off - off.dot(d) * d).norm(), 1.5);
  }
  EXPECT_GT(worst_landmark, 5.0) << "the landmarks are too good for the test to show a gain";
  EXPECT_LT(fitted_sum, landmark_sum / 5);
}

// Stray splats (floaters the masks did not carve away) near the finger.
TEST(FingerFit, StrayPointsDoNotBendTheChain) {
  Hand h = make_hand();
  h.sampled[1] = true;
  auto cloud = sample_cloud(h, 0.15, 0.3, 81);
  const auto lm = mediapipe_like(h, 82);
  Eigen::AlignedBox3f box;
  for (const auto& p : cloud) box.extend(p);
  std::mt19937 rng(83);
  std::uniform_real_distribution<float> uniform(0, 1);
  const std::size_t strays = cloud.size() / 10;
  for (std::size_t i = 0; i < strays; ++i) {
    const Eigen::Vector3f t{uniform(rng), uniform(rng), uniform(rng)};
    cloud.push_back(box.min() + t.cwiseProduct(box.sizes()));
  }
  std::array<FingerFitReport, 5> reports;
  const auto fitted = fit_finger_chains(cloud, lm, {}, &reports);
  ASSERT_TRUE(reports[1].fitted) << reports[1].why;
  print_errors("index with 10% strays", h, 1, fitted, lm);
  const AngleErrors e = angle_errors(h, 1, fitted, lm);
  for (int k = 0; k < 2; ++k) EXPECT_LT(e.fitted[k], 2.0) << "joint " << k;
}

// Splat means spread ~1.7 mm (3-D) about the skin, more than the clean tests' 0.5 mm: the fit
// gets worse but must still beat the landmarks clearly.
TEST(FingerFit, NoisySkinStillBeatsTheLandmarks) {
  const Hand h = whole_hand();
  double fitted_sum = 0, landmark_sum = 0, worst = 0;
  for (unsigned seed = 0; seed < 3; ++seed) {
    const auto cloud = sample_cloud(h, 0.15, 1.0, 101 + 10 * seed);
    const auto lm = mediapipe_like(h, 102 + 10 * seed);
    std::array<FingerFitReport, 5> reports;
    const auto fitted = fit_finger_chains(cloud, lm, {}, &reports);
    for (int f = 1; f < 5; ++f) {
      ASSERT_TRUE(reports[f].fitted) << reports[f].why;
      print_errors("noisy skin", h, f, fitted, lm);
      const AngleErrors e = angle_errors(h, f, fitted, lm);
      for (int k = 0; k < 2; ++k) {
        fitted_sum += e.fitted[k];
        landmark_sum += e.landmarks[k];
        worst = std::max(worst, e.fitted[k]);
      }
    }
  }
  std::printf("noisy skin: mean angle error fitted %.2f, landmarks %.2f, worst fitted %.2f deg\n",
              fitted_sum / 24, landmark_sum / 24, worst);
  EXPECT_LT(fitted_sum, landmark_sum / 3);
  // The worst of 8 angles per seed runs 1.3-4.3 degrees over seeds 0-11 of this noise.
  EXPECT_LT(worst, 5.0);
}

TEST(FingerFit, TouchingFingersAndPalmDoNotDragEachOther) {
  const Hand h = whole_hand();
  const auto cloud = sample_cloud(h, 0.15, 0.3, 21);
  const auto lm = mediapipe_like(h, 22);
  std::array<FingerFitReport, 5> reports;
  const auto fitted = fit_finger_chains(cloud, lm, {}, &reports);
  double fitted_sum = 0, landmark_sum = 0;
  for (int f = 0; f < 5; ++f) {
    ASSERT_TRUE(reports[f].fitted) << f << ": " << reports[f].why;
    const AngleErrors e = angle_errors(h, f, fitted, lm);
    print_errors("whole hand", h, f, fitted, lm);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT(e.fitted[k], f == 0 ? 3.0 : 2.0) << "finger " << f << " joint " << k;
      fitted_sum += e.fitted[k];
      landmark_sum += e.landmarks[k];
    }
    const auto truth = h.fingers[f].joints();
    for (int j = 1; j < 4; ++j) {
      EXPECT_LT((fitted[1 + 4 * f + j] - truth[j]).norm(), 2.0) << "finger " << f << " joint " << j;
    }
  }
  EXPECT_LT(fitted_sum / 10, 1.0);
  EXPECT_GT(landmark_sum / 10, 3.0);
}

TEST(FingerFit, SameAnswerAtAnotherScaleAndOrientation) {
  const Hand h = whole_hand();
  const auto cloud = sample_cloud(h, 0.1, 0.3, 31);
  const auto lm = mediapipe_like(h, 32);
  const auto fitted = fit_finger_chains(cloud, lm, {});

  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(2.5, -1.0, 7.0);
  const double scale = 0.01;
  const auto move = [&](const Eigen::Vector3d& x) {
    return Eigen::Vector3d(scale * (rotation * x) + shift);
  };
  std::vector<Eigen::Vector3f> moved_cloud;
  for (const auto& p : cloud) moved_cloud.push_back(move(p.cast<double>()).cast<float>());
  std::array<Eigen::Vector3d, 21> moved_lm;
  for (int i = 0; i < 21; ++i) moved_lm[i] = move(lm[i]);
  const auto moved_fit = fit_finger_chains(moved_cloud, moved_lm, {});
  // The clouds are float: ~1e-6 relative to the shift, i.e. ~1e-4 mm after undoing the scale;
  // the solver's tolerance adds about as much.
  for (int i = 0; i < 21; ++i) {
    EXPECT_LT((move(fitted[i]) - moved_fit[i]).norm() / scale, 0.02) << "point " << i;
  }
}

TEST(FingerFit, SparseFingerIsLeftAsGiven) {
  Hand h = make_hand();
  h.sampled[2] = true;
  auto cloud = sample_cloud(h, 0.15, 0.3, 41);
  const auto lm = mediapipe_like(h, 42);
  // Keep the middle finger's skin only near its tip: its proximal bone sees too few points.
  std::erase_if(cloud, [&](const Eigen::Vector3f& p) { return p.y() < 135; });
  std::array<FingerFitReport, 5> reports;
  const auto fitted = fit_finger_chains(cloud, lm, {}, &reports);
  EXPECT_FALSE(reports[2].fitted);
  EXPECT_NE(reports[2].why.find("fewer than 30"), std::string::npos) << reports[2].why;
  for (int i = 0; i < 21; ++i) EXPECT_EQ(fitted[i], lm[i]) << i;
}

TEST(FingerFit, EmptyCloudChangesNothing) {
  const auto lm = mediapipe_like(make_hand(), 51);
  std::array<FingerFitReport, 5> reports;
  const auto fitted = fit_finger_chains({}, lm, {}, &reports);
  for (int i = 0; i < 21; ++i) EXPECT_EQ(fitted[i], lm[i]) << i;
  for (const auto& r : reports) {
    EXPECT_FALSE(r.fitted);
    EXPECT_EQ(r.points, 0);
    EXPECT_FALSE(r.why.empty());
  }
}

TEST(FingerFit, DegenerateLandmarksThrow) {
  std::array<Eigen::Vector3d, 21> lm;
  lm.fill(Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(fit_finger_chains({}, lm, {}), Error);
  lm = mediapipe_like(make_hand(), 61);
  lm[7].x() = std::nan("");
  EXPECT_THROW(fit_finger_chains({}, lm, {}), Error);
}

TEST(FingerFit, BadOptionsAreUsageErrors) {
  const auto lm = mediapipe_like(make_hand(), 71);
  const double nan = std::nan("");
  std::vector<FingerFitOptions> bad(9);
  bad[0].search_radius = 0;
  bad[1].search_radius = nan;
  bad[2].prior_sigma = -1;
  bad[3].prior_sigma = nan;
  bad[4].huber = 0;
  bad[5].huber = nan;
  bad[6].min_points_per_bone = 0;
  bad[7].max_iterations = 0;
  bad[8].search_radius = -0.1;
  for (std::size_t k = 0; k < bad.size(); ++k) {
    EXPECT_THROW(bad[k].check(), UsageError) << k;
    EXPECT_THROW(fit_finger_chains({}, lm, bad[k]), UsageError) << k;
  }
  EXPECT_NO_THROW(FingerFitOptions{}.check());
}

}  // namespace
}  // namespace hs
