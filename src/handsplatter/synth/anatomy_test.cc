#include "handsplatter/synth/anatomy.h"

#include <embree3/rtcore.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "handsplatter/core/error.h"
#include "handsplatter/synth/pose.h"
#include "handsplatter/synth/rig.h"

namespace hs {
namespace {

// Edges of the mesh that pass through a triangle they are not part of: a surface that crosses
// itself has such an edge on one of the two crossing triangles (Moller's edge-triangle test, the
// edges cast as Embree rays). Neighbouring triangles (sharing a vertex) are skipped.
int crossing_edges(const std::vector<Eigen::Vector3d>& vertices,
                   const std::vector<std::array<std::uint32_t, 3>>& faces) {
  RTCDevice device = rtcNewDevice("threads=1");
  RTCScene scene = rtcNewScene(device);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(vertices[i][k]);
  }
  auto* f = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                           3 * sizeof(unsigned), faces.size()));
  for (std::size_t i = 0; i < faces.size(); ++i) {
    for (int k = 0; k < 3; ++k) f[3 * i + k] = faces[i][k];
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& t : faces) {
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  }
  int crossings = 0;
  for (const auto& [a, b] : edges) {
    // Every hit along the edge, skipping the triangles that touch its ends.
    float tnear = 0.0f;
    const Eigen::Vector3d d = vertices[b] - vertices[a];
    const float length = static_cast<float>(d.norm());
    const Eigen::Vector3d u = d / d.norm();
    while (tnear < length) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      RTCRayHit rh{};
      rh.ray.org_x = static_cast<float>(vertices[a].x());
      rh.ray.org_y = static_cast<float>(vertices[a].y());
      rh.ray.org_z = static_cast<float>(vertices[a].z());
      rh.ray.dir_x = static_cast<float>(u.x());
      rh.ray.dir_y = static_cast<float>(u.y());
      rh.ray.dir_z = static_cast<float>(u.z());
      rh.ray.tnear = tnear;
      rh.ray.tfar = length;
      rh.ray.mask = 0xffffffffu;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &context, &rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
      const auto& t = faces[rh.hit.primID];
      const bool neighbour = t[0] == a || t[1] == a || t[2] == a || t[0] == b || t[1] == b || t[2] == b;
      if (!neighbour) {
        ++crossings;
        break;
      }
      tnear = std::nextafter(rh.ray.tfar, std::numeric_limits<float>::infinity());
    }
  }
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
  return crossings;
}

TEST(Anatomy, DefaultIsTheRig) {
  const HandAsset asset = load_hand_asset(Handedness::kLeft);
  const HandRig rig(asset, SubjectShape{});
  EXPECT_TRUE(HandAnatomy{}.is_identity());
  HandAnatomy almost;
  almost.girth[1][1] = 1.0 + 1e-9;
  EXPECT_FALSE(almost.is_identity());
  for (std::size_t v = 0; v < asset.vertices.size(); ++v) {
    EXPECT_LT((rig.bind().vertices[v] - asset.vertices[v]).norm(), 1e-12);
  }
}

TEST(Anatomy, PalmWidthAndGirthScaleWhatTheySay) {
  const HandAsset asset = load_hand_asset(Handedness::kRight);
  const HandRig plain(asset, SubjectShape{});
  SubjectShape shape;
  shape.anatomy.palm_width = 1.1;
  shape.anatomy.girth[1][2] = 1.2;  // index middle phalanx
  const HandRig shaped(asset, shape);
  const auto& P = plain.bind().bind_joints;
  const auto& S = shaped.bind().bind_joints;
  const Eigen::Vector3d r = plain.radial_direction();
  // MCPs move apart across the palm by the factor, and keep their place along it.
  EXPECT_NEAR((S[6] - S[21]).dot(r), 1.1 * (P[6] - P[21]).dot(r), 1e-9);
  EXPECT_NEAR((S[6] - S[0]).dot(plain.palmar_normal()), (P[6] - P[0]).dot(plain.palmar_normal()), 1e-9);
  // A vertex skinned (almost) to the index middle phalanx alone sits 1.2x as far from its axis;
  // its place along the axis is where the bone (unchanged in length) was.
  int checked = 0;
  for (std::size_t v = 0; v < asset.vertices.size(); ++v) {
    float w7 = 0;
    for (int k = 0; k < 4; ++k) w7 += asset.skin_joints[v][k] == 7 ? asset.skin_weights[v][k] : 0.0f;
    if (w7 < 0.9f) continue;
    const Eigen::Vector3d u = (P[8] - P[7]).normalized();
    const Eigen::Vector3d before = asset.vertices[v] - P[7];
    const Eigen::Vector3d after = shaped.bind().vertices[v] - S[7];
    const Eigen::Vector3d u2 = (S[8] - S[7]).normalized();
    const double r0 = (before - before.dot(u) * u).norm(), r1 = (after - after.dot(u2) * u2).norm();
    EXPECT_NEAR(r1 / r0, 1.0 + 0.2 * w7, 0.01);
    EXPECT_NEAR(after.dot(u2), before.dot(u), 0.05);
    ++checked;
  }
  EXPECT_GT(checked, 5);
}

TEST(Anatomy, RandomHandsKeepTheirSkinWhole) {
  // Across random adults, children and the wide training draws: no triangle turns inside out
  // in the shaped bind pose, no edge stretches or shrinks to half or double (the worst are 1 mm
  // edges in the webs between two fingers, whose two bones pull them apart differently), and
  // the posed skin crosses itself no more often than the model's own proportions do, extended
  // and relaxed. In a fist, thicker fingers press into each other and the palm (skinning knows
  // no contact), so a few more crossings are allowed there. The wide training draws scale a
  // digit's bones far apart, which pulls a few edges under 2 mm (the web between the ring and
  // small fingers, the skin over the thumb's IP) to a quarter or 2.5 times their length; longer
  // edges keep the same bounds.
  for (const auto& [model, hand] : {std::pair{HandMesh::kWebXR, Handedness::kLeft},
                                    std::pair{HandMesh::kWebXR, Handedness::kRight},
                                    std::pair{HandMesh::kMakeHuman, Handedness::kLeft}}) {
    SCOPED_TRACE(hand_mesh_name(model));
    const HandAsset asset = load_hand_asset(hand, model);
    const HandRig plain(asset, SubjectShape{});
    const std::array<std::string, 3> poses = {"extended", "rest", "fist"};
    std::array<int, 3> baseline_n{};
    for (int p = 0; p < 3; ++p) {
      baseline_n[p] = crossing_edges(plain.pose(named_pose(poses[p], plain.bind_angles())).vertices, asset.faces);
    }
    for (int k = 0; k < 6; ++k) {
      SubjectShape shape;
      shape.anatomy = random_anatomy(100 + k, k >= 4  ? AnatomyPopulation::kWide
                                              : k % 2 ? AnatomyPopulation::kChild
                                                      : AnatomyPopulation::kAdult);
      const HandRig rig(asset, shape);
      for (std::size_t t = 0; t < asset.faces.size(); ++t) {
        const auto& f = asset.faces[t];
        auto normal = [&](const std::vector<Eigen::Vector3d>& x) {
          return (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]);
        };
        const Eigen::Vector3d n0 = normal(asset.vertices), n1 = normal(rig.bind().vertices);
        if (n0.norm() < 1e-9) continue;  // the file's own degenerate triangles
        EXPECT_GT(n0.normalized().dot(n1.normalized()), 0.0) << "face " << t << " anatomy " << k;
        for (int e = 0; e < 3; ++e) {
          const double before = (asset.vertices[f[e]] - asset.vertices[f[(e + 1) % 3]]).norm();
          const double after = (rig.bind().vertices[f[e]] - rig.bind().vertices[f[(e + 1) % 3]]).norm();
          const bool seam = k >= 4 && before < 2.0;
          if (before > 1e-6) {
            EXPECT_GT(after / before, seam ? 0.2 : 0.5) << "edge of face " << t << " anatomy " << k;
            EXPECT_LT(after / before, seam ? 2.5 : 2.0) << "edge of face " << t << " anatomy " << k;
          }
        }
      }
      for (int p = 0; p < 3; ++p) {
        const int crossings =
            crossing_edges(rig.pose(named_pose(poses[p], rig.bind_angles())).vertices, asset.faces);
        const double allowed = poses[p] == "fist" ? 1.4 : 1.1;
        EXPECT_LE(crossings, allowed * baseline_n[p] + 2)
            << poses[p] << " anatomy " << k << " (the model's own: " << baseline_n[p] << ")";
        std::printf("%s %s %s anatomy %d: %d crossing edges (model %d)\n",
                    std::string(hand_mesh_name(model)).c_str(),
                    std::string(handedness_name(hand)).c_str(), poses[p].c_str(), k, crossings,
                    baseline_n[p]);
      }
    }
  }
}

TEST(Anatomy, EveryPoseFamilyBendsBothModelsWhereTheirJointsAre) {
  // Both hand models through every clinical pose: the skin stays whole across the knuckles (no
  // edge torn to far beyond its bind length or crushed to nothing: linear blend skinning reaches
  // x0.03-x3.9 at the knuckles of a fist in both), no fingertip goes through the plane of the
  // palm's joints in a fist (MakeHuman's fingertips stop 5 mm palmar of it, inside the palm's
  // flesh, the WebXR hand's 19 mm: BENCHMARKS.md, synth), the thumb reaches toward the fingers
  // in opposition and lies on them in a fist, and the posed skin crosses itself about as often
  // as the other model's does (skinning knows no contact; a fist has hundreds in both).
  const std::vector<std::string> poses = {"extended", "rest", "fist", "hook", "tabletop",
                                          "claw", "isolated", "opposition"};
  std::map<std::string, int> webxr_crossings;
  for (HandMesh model : {HandMesh::kWebXR, HandMesh::kMakeHuman}) {
    const HandAsset asset = load_hand_asset(Handedness::kRight, model);
    const HandRig rig(asset, SubjectShape{});
    double extended_thumb = 0;
    for (const std::string& pose : poses) {
      const std::string at = std::string(hand_mesh_name(model)) + " " + pose;
      const PosedHand posed = rig.pose(named_pose(pose, rig.bind_angles()));
      double most = 0, least = 1e9;
      for (const auto& f : asset.faces) {
        for (int e = 0; e < 3; ++e) {
          const double before = (asset.vertices[f[e]] - asset.vertices[f[(e + 1) % 3]]).norm();
          if (before < 0.2) continue;
          const double after = (posed.vertices[f[e]] - posed.vertices[f[(e + 1) % 3]]).norm();
          most = std::max(most, after / before);
          least = std::min(least, after / before);
        }
      }
      EXPECT_LT(most, 4.0) << at;
      EXPECT_GT(least, 0.02) << at;
      const auto& J = posed.joints;
      double deepest = 1e9;  // the fingertips' height over the palm's joint plane, palmar +
      for (int f = 1; f < kFingerCount; ++f) {
        const int tip = finger_first_joint(static_cast<Finger>(f)) + 4;
        deepest = std::min(deepest, (J[tip] - J[0]).dot(rig.palmar_normal()));
      }
      if (pose == "fist") {
        EXPECT_GT(deepest, 0.0) << at;
      }
      double thumb_to_fingers = 1e9;  // the thumb tip to the nearest finger bone
      for (int f = 1; f < kFingerCount; ++f) {
        for (int j = 1; j < 4; ++j) {
          const int a = finger_first_joint(static_cast<Finger>(f)) + j;
          const Eigen::Vector3d ab = J[a + 1] - J[a];
          const double t = std::clamp((J[4] - J[a]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
          thumb_to_fingers = std::min(thumb_to_fingers, (J[a] + t * ab - J[4]).norm());
        }
      }
      if (pose == "extended") extended_thumb = thumb_to_fingers;
      if (pose == "opposition") {
        EXPECT_LT(thumb_to_fingers, extended_thumb - 10) << at;
      }
      if (pose == "fist") {
        EXPECT_LT(thumb_to_fingers, 15.0) << at;
      }
      const int crossings = crossing_edges(posed.vertices, asset.faces);
      if (model == HandMesh::kWebXR) {
        webxr_crossings[pose] = crossings;
      } else {
        EXPECT_LE(crossings, 2 * webxr_crossings[pose] + 80) << at;
      }
      std::printf("%s: edges x%.2f..x%.2f, fingertips %.1f mm over the palm's joints, thumb tip "
                  "%.1f mm from a finger, %d crossing edges\n", at.c_str(), least, most, deepest,
                  thumb_to_fingers, crossings);
    }
  }
}

TEST(Anatomy, RandomDrawsAreSeededAndSpreadAsPublished) {
  const HandAnatomy a = random_anatomy(5, AnatomyPopulation::kAdult);
  const HandAnatomy b = random_anatomy(5, AnatomyPopulation::kAdult);
  EXPECT_EQ(a.bone_length, b.bone_length);
  EXPECT_EQ(a.girth, b.girth);
  EXPECT_NE(random_anatomy(6, AnatomyPopulation::kAdult).bone_length, a.bone_length);
  // Over many draws: mean near 1, SD near the 4-5% the literature gives, nothing past 2.5 SD.
  double sum = 0, sum2 = 0, child_girth = 0;
  int n = 0;
  for (int s = 0; s < 400; ++s) {
    const HandAnatomy r = random_anatomy(1000 + s, AnatomyPopulation::kAdult);
    const double v = r.bone_length[1][1];
    sum += v;
    sum2 += v * v;
    ++n;
    EXPECT_LE(std::abs(v - 1.0), 2.5 * 0.04 + 1e-12);
    child_girth += random_anatomy(1000 + s, AnatomyPopulation::kChild).girth[2][2] / 400;
    check_anatomy(r, "draw");
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.01);
  EXPECT_NEAR(sd, 0.04, 0.008);
  EXPECT_NEAR(child_girth, 1.08, 0.02);
}

TEST(Anatomy, WideDrawsScaleEachKindOfBoneAndKeepTheAdultSpreadBetweenFingers) {
  EXPECT_EQ(resolve_anatomy("wide", 5).bone_length, random_anatomy(5, AnatomyPopulation::kWide).bone_length);
  EXPECT_NE(random_anatomy(6, AnatomyPopulation::kWide).bone_length,
            random_anatomy(5, AnatomyPopulation::kWide).bone_length);
  // A factor uniform within 25% per kind of bone: over draws its SD is 0.25 / sqrt(3) = 0.144
  // (with the adult 4% on top, 0.149), proximal / middle phalanx ratios run from about 0.6 to
  // 1.67 times the rig's, while neighbouring fingers' same bones stay within the adult spread of
  // each other (what keeps the webs whole, RandomHandsKeepTheirSkinWhole); girth as an adult's.
  double sum = 0, sum2 = 0, girth2 = 0, least_ratio = 2, most_ratio = 0, apart = 0;
  const int n = 400;
  for (int s = 0; s < n; ++s) {
    const HandAnatomy w = random_anatomy(1000 + s, AnatomyPopulation::kWide);
    check_anatomy(w, "wide draw");
    const double v = w.bone_length[1][1];
    sum += v;
    sum2 += v * v;
    girth2 += (w.girth[2][2] - 1.0) * (w.girth[2][2] - 1.0) / n;
    least_ratio = std::min(least_ratio, w.bone_length[1][1] / w.bone_length[1][2]);
    most_ratio = std::max(most_ratio, w.bone_length[1][1] / w.bone_length[1][2]);
    apart = std::max(apart, std::abs(std::log(w.bone_length[1][1] / w.bone_length[2][1])));
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(sd, 0.149, 0.015);
  EXPECT_NEAR(std::sqrt(girth2), 0.055, 0.01);
  EXPECT_LT(least_ratio, 0.7);
  EXPECT_GT(most_ratio, 1.4);
  EXPECT_LT(apart, 2.5 * 0.04 * 2);
}

TEST(AnatomyFile, ReadsWhatItWritesAndNamesWhatIsWrong) {
  const HandAnatomy a = random_anatomy(9, AnatomyPopulation::kAdult);
  const HandAnatomy back = parse_anatomy_json(anatomy_to_json(a).dump(), "a.json");
  for (int f = 0; f < kFingerCount; ++f) {
    for (int b = 0; b < bone_count(static_cast<Finger>(f)); ++b) {
      EXPECT_DOUBLE_EQ(back.bone_length[f][b], a.bone_length[f][b]);
      EXPECT_DOUBLE_EQ(back.girth[f][b], a.girth[f][b]);
    }
  }
  EXPECT_DOUBLE_EQ(back.palm_width, a.palm_width);
  auto message = [](const std::string& text) {
    try {
      parse_anatomy_json(text, "hand.json");
    } catch (const Error& e) {
      return std::string(e.what()) + " @ " + e.where();
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{").find("hand.json at byte"), std::string::npos);
  EXPECT_NE(message("[]").find("JSON object"), std::string::npos);
  EXPECT_NE(message(R"({"palm": 1})").find("unknown key \"palm\""), std::string::npos);
  EXPECT_NE(message(R"({"bone_length": {"thumb": [1, 1, 1, 1]}})").find("list of 3"), std::string::npos);
  EXPECT_NE(message(R"({"bone_length": {"toe": [1, 1, 1]}})").find("unknown finger"), std::string::npos);
  EXPECT_NE(message(R"({"girth": {"index": [1, 1, 3, 1]}})").find("girth.index[2]"), std::string::npos);
  EXPECT_NE(message(R"({"palm_width": "wide"})").find("must be a number"), std::string::npos);
  EXPECT_NE(message(R"({"palm_thickness": 0.1})").find("palm_thickness"), std::string::npos);
  EXPECT_THROW(resolve_anatomy("huge", 1), UsageError);
  // The names a cohort accepts are the named anatomies, not files.
  for (const char* name : {"default", "random", "child", "wide"}) EXPECT_TRUE(named_anatomy(name, 1)) << name;
  EXPECT_FALSE(named_anatomy("a.json", 1));
  EXPECT_FALSE(named_anatomy("huge", 1));
}

}  // namespace
}  // namespace hs
