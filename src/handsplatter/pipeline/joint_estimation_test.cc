#include "handsplatter/pipeline/joint_estimation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>

#include "handsplatter/pipeline/angle_rows.h"
#include "handsplatter/reconstruct/test_scene.h"

namespace hs {
namespace {

constexpr double kRad = std::numbers::pi / 180.0;

// A right hand (mm) centred near the origin, palm in the x-z plane facing -y (toward camera 0's
// side), fingers along +z; flexion bends the fingers toward the palmar side (-y).
HandLandmarks3 flexed_hand(double mcp, double pip, double dip) {
  HandLandmarks3 p;
  // Build it in the goniometry test's frame (palm z = 0, fingers +y, palmar +z), then map
  // (x, y, z) -> (x, -z, y - 90) so the hand stands up around the origin.
  auto place = [](const Eigen::Vector3d& q) { return Eigen::Vector3d(q.x(), -q.z(), q.y() - 90); };
  std::array<Eigen::Vector3d, 21> q;
  q[0] = {0, 0, 0};
  const double mcp_x[4] = {30, 10, -10, -28};
  for (int f = 0; f < 4; ++f) {
    const int base = 5 + 4 * f;
    q[base] = {mcp_x[f], 80, 0};
    double total = 0;
    const double flex[3] = {mcp, pip, dip}, length[3] = {45, 25, 20};
    for (int b = 0; b < 3; ++b) {
      total += flex[b];
      q[base + b + 1] = q[base + b] + length[b] * (Eigen::AngleAxisd(total * kRad, Eigen::Vector3d::UnitX()) *
                                                   Eigen::Vector3d::UnitY());
    }
  }
  q[1] = {25, 15, 0};
  q[2] = {50, 40, 0};
  q[3] = {65, 62, 5};
  q[4] = {75, 80, 10};
  for (int i = 0; i < 21; ++i) p[i] = place(q[i]);
  return p;
}

std::vector<Eigen::Vector3f> bone_cloud(const HandLandmarks3& p, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> t(0, 1), angle(0, 2 * std::numbers::pi);
  std::vector<Eigen::Vector3f> cloud;
  for (int l = 1; l < 21; ++l) {
    const Eigen::Vector3d a = p[proximal_landmark(l)], b = p[l];
    const Eigen::Vector3d axis = (b - a).normalized();
    const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
    for (int i = 0; i < 300; ++i) {
      const double s = t(rng), th = angle(rng);
      cloud.push_back((a + s * (b - a) + 8.0 * (std::cos(th) * u + std::sin(th) * v)).cast<float>());
    }
  }
  return cloud;
}

struct Scene {
  HandLandmarks3 truth = flexed_hand(30, 45, 15);
  std::vector<PosedCamera> views = testing::ring_of_cameras(16, 450.0, 60.0);
  std::vector<ViewObservation> observations;
  std::vector<cv::Mat> masks = std::vector<cv::Mat>(16);
  // `observed` is what the landmark detector reports (default: the truth itself).
  explicit Scene(double noise_px, std::optional<HandLandmarks3> observed = std::nullopt) {
    const HandLandmarks3 seen = observed.value_or(truth);
    std::mt19937 rng(9);
    std::normal_distribution<double> noise(0, noise_px);
    for (int v = 0; v < 16; ++v) {
      ViewObservation o;
      o.view = v;
      o.presence = 0.95;
      for (int l = 0; l < 21; ++l) {
        o.pixels[l] = views[v].camera.img_from_cam(views[v].cam_from_world * seen[l]) +
                      Eigen::Vector2d{noise(rng), noise(rng)};
      }
      observations.push_back(o);
    }
  }
};

TEST(JointEstimation, MethodNamesReadBack) {
  for (Triangulation t : {Triangulation::kPaper, Triangulation::kRobust}) {
    for (Refinement r : all_refinements()) {
      const auto m = estimation_method_from_name(std::string(triangulation_name(t)) + "+" +
                                                 std::string(refinement_name(r)));
      ASSERT_TRUE(m);
      EXPECT_EQ(m->triangulation, t);
      EXPECT_EQ(m->refinement, r);
    }
  }
  for (const char* bad : {"robust", "robust+", "+none", "robust+magic", "sparse+none", ""}) {
    EXPECT_FALSE(estimation_method_from_name(bad)) << bad;
  }
}

TEST(JointEstimation, RobustTriangulationRecoversTheAnglesClosely) {
  const Scene scene(0.7);
  const auto by_landmark = observations_by_landmark(scene.observations);
  const HandEstimate hand = estimate_hand(Triangulation::kRobust, Refinement::kNone, scene.views,
                                          by_landmark, scene.masks, {}, nullptr,
                                          Handedness::kRight, JointEstimationOptions{});
  for (int l = 0; l < 21; ++l) {
    ASSERT_FALSE(hand.points[l].excluded) << l << ": " << hand.points[l].qc;
    EXPECT_LT((hand.points[l].position - scene.truth[l]).norm(), 1.0);  // mm
  }
  const auto rows = angle_rows(hand, AngleDefinition::kAnatomical, Handedness::kRight, "s1");
  ASSERT_EQ(rows.size(), 14u);
  for (const auto& row : rows) {
    const double truth =
        *joint_angle_deg(scene.truth, row.joint, AngleDefinition::kAnatomical, Handedness::kRight);
    ASSERT_TRUE(row.angle_deg.has_value()) << row.why;
    // Sub-millimetre points on 20-45 mm bones: the angle error stays within a few degrees.
    EXPECT_NEAR(*row.angle_deg, truth, 3.0) << finger_name(row.joint.finger) << " "
                                            << joint_name(row.joint.joint);
    EXPECT_EQ(row.method, "robust+none+anatomical");
    EXPECT_EQ(row.views, 16);
  }
}

TEST(JointEstimation, PaperTriangulationAndHillClimbRunOnTheCloud) {
  const Scene scene(0.7);
  const auto cloud = bone_cloud(scene.truth, 3);
  const DensityField field(cloud, hand_frame(cloud));
  const auto by_landmark = observations_by_landmark(scene.observations);
  const HandEstimate paper = estimate_hand(Triangulation::kPaper, Refinement::kHillClimb,
                                           scene.views, by_landmark, scene.masks, cloud, &field,
                                           Handedness::kRight, JointEstimationOptions{});
  const HandEstimate robust = estimate_hand(Triangulation::kRobust, Refinement::kNone,
                                            scene.views, by_landmark, scene.masks, cloud, &field,
                                            Handedness::kRight, JointEstimationOptions{});
  double paper_error = 0, robust_error = 0;
  for (int l = 0; l < 21; ++l) {
    ASSERT_FALSE(paper.points[l].excluded) << l << ": " << paper.points[l].qc;
    paper_error += (paper.points[l].position - scene.truth[l]).norm() / 21;
    robust_error += (robust.points[l].position - scene.truth[l]).norm() / 21;
    // Hill climbing only moves a joint across the hand's axis, never by more than it steps.
    EXPECT_LE((paper.points[l].position - paper.points[l].triangulated.position).norm(),
              paper.points[l].hill_climb.steps * 0.001 * field.frame().length + 1e-9);
  }
  // The paper's median of supported cloud points lies on the fingers' 8 mm shell, and at the
  // tips it is pulled back along the bone (the shell ends there): millimetres off the true
  // joint centre, where a triangulation of the landmarks themselves is sub-millimetre.
  EXPECT_LT(paper_error, 8.0);
  EXPECT_LT(robust_error, 1.0);
  EXPECT_LT(robust_error, paper_error);
}

TEST(JointEstimation, FingerFitCorrectsLandmarksOffTheJoints) {
  // MediaPipe's PIP and DIP sit a few mm proximal of the joints: 3 mm back along the bone.
  HandLandmarks3 observed = flexed_hand(30, 45, 15);
  for (int base : {5, 9, 13, 17}) {
    for (int l : {base + 1, base + 2}) {
      observed[l] -= 3.0 * (observed[l] - observed[proximal_landmark(l)]).normalized();
    }
  }
  const Scene scene(0.5, observed);
  const auto cloud = bone_cloud(scene.truth, 4);
  const auto by_landmark = observations_by_landmark(scene.observations);
  double error[2] = {0, 0};
  int n = 0;
  for (Refinement r : {Refinement::kNone, Refinement::kFingerFit}) {
    const HandEstimate hand = estimate_hand(Triangulation::kRobust, r, scene.views, by_landmark,
                                            scene.masks, cloud, nullptr, Handedness::kRight, JointEstimationOptions{});
    for (const auto& row : angle_rows(hand, AngleDefinition::kPaper, Handedness::kRight, "s1")) {
      if (row.joint.finger == Finger::kThumb || row.joint.joint == Joint::kMCP) continue;
      ASSERT_TRUE(row.angle_deg.has_value()) << row.why;
      EXPECT_EQ(row.method, r == Refinement::kNone ? "robust+none+paper" : "robust+fingerfit+paper");
      const double truth = *joint_angle_deg(scene.truth, row.joint, AngleDefinition::kPaper, Handedness::kRight);
      error[r == Refinement::kFingerFit] += std::abs(*row.angle_deg - truth);
      n += r == Refinement::kFingerFit;
    }
  }
  ASSERT_EQ(n, 8);
  EXPECT_GT(error[0] / n, 3.0);  // the landmarks' own angles are off
  EXPECT_LT(error[1] / n, 0.5 * error[0] / n);
}

TEST(JointEstimation, PoorCoverageIsExcludedWithAReason) {
  Scene scene(0.5);
  scene.observations.resize(2);  // the hand found in two views only
  const auto rows_source = estimate_hand(Triangulation::kRobust, Refinement::kNone, scene.views,
                                         observations_by_landmark(scene.observations),
                                         scene.masks, {}, nullptr, Handedness::kRight, JointEstimationOptions{});
  EXPECT_TRUE(rows_source.points[6].excluded);
  const auto rows = angle_rows(rows_source, AngleDefinition::kPaper, Handedness::kRight, "s1");
  for (const auto& row : rows) {
    EXPECT_FALSE(row.angle_deg.has_value());
    EXPECT_NE(row.why.find("views"), std::string::npos) << row.why;
  }
}

TEST(JointEstimation, PointFewViewsAgreeOnFailsQc) {
  // Landmark 10 (middle PIP) lands somewhere else in 13 of the 16 views, as a hidden finger's
  // does: the 3 that agree make a point, but not one to trust.
  Scene scene(0.5);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi), distance(40, 120);
  for (int v = 3; v < 16; ++v) {
    const double a = angle(rng), d = distance(rng);
    scene.observations[v].pixels[10] += d * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  const auto hand = estimate_hand(Triangulation::kRobust, Refinement::kNone, scene.views,
                                  observations_by_landmark(scene.observations), scene.masks, {},
                                  nullptr, Handedness::kRight, JointEstimationOptions{});
  ASSERT_TRUE(hand.points[10].triangulated.valid);
  EXPECT_TRUE(hand.points[10].excluded);
  EXPECT_NE(hand.points[10].qc.find("agree"), std::string::npos) << hand.points[10].qc;
  EXPECT_FALSE(hand.points[9].excluded) << hand.points[9].qc;
}

TEST(JointEstimation, PointOutsideTheMasksFailsQc) {
  Scene scene(0.5);
  for (int v = 0; v < 16; ++v) {
    scene.masks[v] = cv::Mat(480, 640, CV_8UC1, cv::Scalar(0));  // segmentation found nothing
  }
  const auto hand = estimate_hand(Triangulation::kRobust, Refinement::kNone, scene.views,
                                  observations_by_landmark(scene.observations), scene.masks, {},
                                  nullptr, Handedness::kRight, JointEstimationOptions{});
  EXPECT_TRUE(hand.points[10].excluded);
  EXPECT_NE(hand.points[10].qc.find("mask"), std::string::npos);
}

TEST(AngleRows, AnImpossibleAngleIsExcludedWithTheReason) {
  // Every point passes QC, but the index DIP's landmarks put the distal phalanx bent 160 degrees
  // back over the finger, as disagreeing views of a curled finger can.
  HandEstimate hand;
  const HandLandmarks3 p = flexed_hand(20, 30, 10);
  for (int l = 0; l < kNumLandmarks; ++l) {
    hand.points[l].position = p[l];
    hand.points[l].triangulated.valid = true;
    hand.points[l].triangulated.views_used = {0, 1, 2, 3};
    hand.points[l].excluded = false;
    hand.points[l].qc = "ok";
  }
  const Eigen::Vector3d middle = p[7] - p[6];
  const Eigen::Vector3d back = Eigen::AngleAxisd(-160 * kRad, Eigen::Vector3d::UnitX()) * middle;
  hand.points[8].position = p[7] + back.normalized() * 20.0;
  for (AngleDefinition d : {AngleDefinition::kAnatomical, AngleDefinition::kPaper}) {
    for (const auto& row : angle_rows(hand, d, Handedness::kRight, "s1")) {
      if (row.joint == JointId{Finger::kIndex, Joint::kDIP}) {
        EXPECT_FALSE(row.angle_deg.has_value()) << *row.angle_deg;
        EXPECT_NE(row.why.find("beyond what a joint can do"), std::string::npos) << row.why;
      } else {
        EXPECT_TRUE(row.angle_deg.has_value()) << row.why;
      }
    }
  }
  EXPECT_TRUE(within_joint_limits(-45) && within_joint_limits(110));
  EXPECT_FALSE(within_joint_limits(-150) || within_joint_limits(140));
}

TEST(AngleRows, LandmarksUsedFollowTheDefinition) {
  EXPECT_EQ(landmarks_used({Finger::kIndex, Joint::kMCP}, AngleDefinition::kPaper),
            (std::vector<int>{0, 5, 6}));
  EXPECT_EQ(landmarks_used({Finger::kRing, Joint::kDIP}, AngleDefinition::kAnatomical),
            (std::vector<int>{0, 5, 14, 15, 16, 17}));
  EXPECT_EQ(landmarks_used({Finger::kThumb, Joint::kIP}, AngleDefinition::kAnatomical),
            (std::vector<int>{0, 2, 3, 4, 5, 17}));
}

TEST(JointEstimation, HandFitGivesEveryAngleAnIntervalAroundTheTruth) {
  const Scene scene(1.0);
  const auto hand = estimate_hand(Triangulation::kRobust, Refinement::kHandFit, scene.views,
                                  observations_by_landmark(scene.observations), scene.masks, {},
                                  nullptr, Handedness::kRight, JointEstimationOptions{});
  ASSERT_TRUE(hand.fit && hand.fit->fitted) << (hand.fit ? hand.fit->failure : "");
  const auto rows = angle_rows(hand, AngleDefinition::kAnatomical, Handedness::kRight, "s1");
  ASSERT_EQ(rows.size(), measured_joints().size());
  for (const auto& row : rows) {
    EXPECT_EQ(row.method, "robust+handfit+anatomical");
    ASSERT_TRUE(row.angle_deg && row.ci95_low && row.ci95_high)
        << finger_name(row.joint.finger) << " " << joint_name(row.joint.joint) << ": " << row.why;
    EXPECT_LE(*row.ci95_low, *row.angle_deg);
    EXPECT_GE(*row.ci95_high, *row.angle_deg);
    const double truth = *joint_angle_deg(scene.truth, row.joint, AngleDefinition::kAnatomical,
                                          Handedness::kRight);
    EXPECT_NEAR(*row.angle_deg, truth, 3.0) << finger_name(row.joint.finger) << " "
                                            << joint_name(row.joint.joint);
  }
}

TEST(JointEstimation, HandFitReportsAJointWhoseIntervalIsTooWideAsWide) {
  const Scene scene(1.0);
  JointEstimationOptions options;
  options.handfit.max_interval_deg = 1e-3;  // no real interval is this narrow
  const auto hand = estimate_hand(Triangulation::kRobust, Refinement::kHandFit, scene.views,
                                  observations_by_landmark(scene.observations), scene.masks, {},
                                  nullptr, Handedness::kRight, options);
  // A reading all the same: its value and interval, flagged, not deleted.
  for (const auto& row : angle_rows(hand, AngleDefinition::kAnatomical, Handedness::kRight, "s1")) {
    EXPECT_EQ(row.qc, handfit::Verdict::kWide);
    EXPECT_TRUE(row.angle_deg);
    EXPECT_NE(row.why.find("95% interval"), std::string::npos) << row.why;
    EXPECT_TRUE(row.ci95_low && row.ci95_high);
  }
}

TEST(JointEstimation, AFailedHandFitGivesItsReasonOncePerJoint) {
  const Scene scene(1.0);
  auto observations = observations_by_landmark(scene.observations);
  observations[0].clear();  // no view found the wrist
  const auto hand = estimate_hand(Triangulation::kRobust, Refinement::kHandFit, scene.views, observations,
                                  scene.masks, {}, nullptr, Handedness::kRight, JointEstimationOptions{});
  ASSERT_TRUE(hand.fit);
  ASSERT_FALSE(hand.fit->fitted);
  for (const auto& row : angle_rows(hand, AngleDefinition::kAnatomical, Handedness::kRight, "s1")) {
    EXPECT_FALSE(row.angle_deg);
    EXPECT_EQ(row.why, "hand fit failed: " + hand.fit->failure);
    EXPECT_NE(row.why.find("wrist"), std::string::npos) << row.why;
  }
}

// Issue 33's situation: the palm detector found the hand in a few views and the rest were
// recovered from them (the landmark model run on crops the pipeline chose), every recovered
// view agreeing with the detected ones. Each method must refuse the hand, with the reason.
TEST(JointEstimation, AHandTheDetectorFoundInTooFewViewsIsNotMeasuredByAnyMethod) {
  Scene scene(1.0);
  for (auto& o : scene.observations) o.detected = o.view < 3;  // 3 found, 13 recovered
  for (Refinement r : {Refinement::kNone, Refinement::kHandFit}) {
    const auto hand = estimate_hand(Triangulation::kRobust, r, scene.views,
                                    observations_by_landmark(scene.observations), scene.masks, {},
                                    nullptr, Handedness::kRight, JointEstimationOptions{});
    EXPECT_NE(hand.failure.find("found the hand in only 3 of the 16 views (4 needed"), std::string::npos)
        << hand.failure;
    for (const auto& row : angle_rows(hand, AngleDefinition::kAnatomical, Handedness::kRight, "s1")) {
      EXPECT_FALSE(row.angle_deg) << row.why;
      EXPECT_EQ(row.why, hand.failure);
    }
  }
  // With one more detected view it is measured, and no interval is zero or misses the truth by
  // more than its own width.
  for (auto& o : scene.observations) o.detected = o.view < 4;
  const auto hand = estimate_hand(Triangulation::kRobust, Refinement::kHandFit, scene.views,
                                  observations_by_landmark(scene.observations), scene.masks, {},
                                  nullptr, Handedness::kRight, JointEstimationOptions{});
  EXPECT_TRUE(hand.failure.empty());
  for (const auto& row : angle_rows(hand, AngleDefinition::kAnatomical, Handedness::kRight, "s1")) {
    ASSERT_TRUE(row.ci95_low && row.ci95_high) << row.why;
    EXPECT_GT(*row.ci95_high - *row.ci95_low, 0.1);
    if (!row.angle_deg) continue;
    const double truth = *joint_angle_deg(scene.truth, row.joint, AngleDefinition::kAnatomical,
                                          Handedness::kRight);
    EXPECT_LT(std::abs(*row.angle_deg - truth), *row.ci95_high - *row.ci95_low)
        << finger_name(row.joint.finger) << " " << joint_name(row.joint.joint);
  }
}

TEST(JointEstimation, RecoveredViewsMoveTheFitButAddNoCertainty) {
  Scene scene(1.0);
  auto fit_with = [&](int detected) {
    for (auto& o : scene.observations) o.detected = o.view < detected;
    return estimate_hand(Triangulation::kRobust, Refinement::kHandFit, scene.views,
                         observations_by_landmark(scene.observations), scene.masks, {}, nullptr,
                         Handedness::kRight, JointEstimationOptions{});
  };
  const auto all = fit_with(16), few = fit_with(5);
  ASSERT_TRUE(all.fit && all.fit->fitted && few.fit && few.fit->fitted);
  // The same solution (the detected flag weighs nothing in the fit itself) ...
  for (int l = 0; l < 21; ++l) EXPECT_LT((all.fit->joints[l] - few.fit->joints[l]).norm(), 1e-9);
  // ... with the views' scatter five views give, not sixteen (the shared error is the same).
  for (const JointId& joint : measured_joints()) {
    const auto a = all.fit->interval(joint, AngleDefinition::kAnatomical);
    const auto f = few.fit->interval(joint, AngleDefinition::kAnatomical);
    ASSERT_TRUE(a && f);
    EXPECT_GT(f->sd_views_deg, 1.3 * a->sd_views_deg)
        << finger_name(joint.finger) << " " << joint_name(joint.joint);
    EXPECT_DOUBLE_EQ(f->sd_shared_deg, a->sd_shared_deg);
    EXPECT_GT(f->high_deg - f->low_deg, a->high_deg - a->low_deg);
  }
}

}  // namespace
}  // namespace hs
