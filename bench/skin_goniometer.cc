// bench_skin_goniometer [--subjects N] [--spread DEG]
// bench_skin_goniometer --cohort DIR [--at-bind]
//
// Which finger MCP angle is the clinician's? A goniometer's arms lie on the dorsal midlines of
// the metacarpal and the proximal phalanx; synth's truth is the angle between the rig's own
// bones, and the angle code (goniometry/angles.h) reads the MCP against the wrist -> MCP line,
// the only metacarpal 21 points hold. For both hand models, both hands, every clinical pose
// family and N subjects of random anatomy each, this compares the three on the posed mesh: the
// skin's dorsal line over the middle of each bone (30-70% of the way along it) is found by rays
// cast onto the skinned mesh from behind the bone toward the palm, as that bone carries the
// palm's normal, and the goniometer's reading is the angle between the two lines in the plane
// the palm's radial axis is normal to. Prints per model and pose, over fingers and subjects, the
// mean and SD of truth - skin and of angle code - skin (degrees): a difference that is the same
// in every pose is a definition, one that moves with the pose is a measurement error.
// With --cohort, each subject of a `synth-cohort` folder (or a folder of synth captures) is
// posed again from its capture.json and the cohort's truth is printed as truth_angles.csv with
// every finger MCP the skin's reading instead of the rig's (a subject whose re-posed truth
// differs from its capture.json's is an error); with --at-bind, the rig's reading less the
// difference rig - skin in the bind pose, where skinning bends no fold (a goniometer zeroed on
// the unposed mesh).
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench_main.h"
#include "handsplatter/core/error.h"
#include "handsplatter/goniometry/angles.h"
#include "handsplatter/synth/anatomy.h"
#include "handsplatter/synth/capture.h"
#include "handsplatter/synth/hand_asset.h"
#include "handsplatter/synth/pose.h"
#include "handsplatter/synth/ray_mesh.h"
#include "handsplatter/synth/noise.h"
#include "handsplatter/synth/rig.h"

namespace {

using Eigen::Vector3d;

// The skin's dorsal line over the middle of the bone a -> b, toward the palm along `palmar`:
// the principal direction of the hits, oriented a -> b; nullopt with fewer than 5 hits.
std::optional<Vector3d> dorsal_line(const hs::PosedHand& posed, const hs::HandAsset& bind, int a, int b,
                                    const Vector3d& palmar) {
  std::vector<Vector3d> hits;
  for (int k = 0; k <= 8; ++k) {
    const Vector3d c = posed.joints[a] + (0.3 + 0.05 * k) * (posed.joints[b] - posed.joints[a]);
    const Vector3d o = c - 60.0 * palmar;
    if (auto t = hs::nearest_hit(posed.vertices, bind.faces, o, palmar)) hits.push_back(o + *t * palmar);
  }
  if (hits.size() < 5) return std::nullopt;
  Vector3d mean = Vector3d::Zero();
  for (const auto& h : hits) mean += h;
  mean /= static_cast<double>(hits.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& h : hits) scatter += (h - mean) * (h - mean).transpose();
  Vector3d dir = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(2);
  if (dir.dot(posed.joints[b] - posed.joints[a]) < 0) dir = -dir;
  return dir;
}

// Flexion from u to v about `axis` (perpendicular to both after projection), positive when v
// turns from u toward `palmar`.
double flexion_deg(Vector3d u, Vector3d v, const Vector3d& axis, const Vector3d& palmar) {
  u -= u.dot(axis) * axis;
  v -= v.dot(axis) * axis;
  const double sign = u.cross(palmar).dot(axis) >= 0 ? 1.0 : -1.0;
  return sign * std::atan2(u.cross(v).dot(axis), u.dot(v)) * 180.0 / M_PI;
}

// The goniometer's reading of a finger's MCP on the posed skin, or nullopt where a dorsal line
// has too few hits.
std::optional<double> skin_mcp_deg(const hs::HandRig& rig, const hs::PosedHand& posed, hs::Finger finger) {
  const Vector3d radial = (posed.joints[6] - posed.joints[21]).normalized();  // small -> index MCP
  const int base = hs::finger_first_joint(finger);  // metacarpal base; base + 1 the MCP
  const Vector3d palm_of_metacarpal = posed.posed_from_bind[base].linear() * rig.palmar_normal();
  const Vector3d palm_of_proximal = posed.posed_from_bind[base + 1].linear() * rig.palmar_normal();
  const auto metacarpal = dorsal_line(posed, rig.bind(), base, base + 1, palm_of_metacarpal);
  const auto proximal = dorsal_line(posed, rig.bind(), base + 1, base + 2, palm_of_proximal);
  if (!metacarpal || !proximal) return std::nullopt;
  return flexion_deg(*metacarpal, *proximal, radial, palm_of_metacarpal);
}

struct Stat {
  double sum = 0, sum2 = 0;
  int n = 0;
  void add(double x) { sum += x, sum2 += x * x, ++n; }
  double mean() const { return sum / n; }
  double sd() const { return n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / n) / (n - 1))) : 0.0; }
};

double number(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw hs::UsageError("not a number: '" + text + "'", option);
  return value;
}

// One subject's rows of that table (`file` its truth/capture.json).
void print_skin_truth(const std::filesystem::path& subject, const std::filesystem::path& file, bool at_zero) {
  using nlohmann::json;
  std::ifstream in(file);
  const json capture = json::parse(in, nullptr, false);
  if (!capture.is_object()) throw hs::UsageError("not a JSON object", file.string());
  const auto hand = hs::handedness_from_name(capture.at("hand").get<std::string>());
  const auto model = hs::hand_mesh_from_name(capture.at("model").get<std::string>());
  if (!hand || !model) throw hs::UsageError("unknown hand or model", file.string());
  hs::SubjectShape shape;
  shape.scale = capture.at("subject_scale").get<double>();
  shape.anatomy = hs::resolve_anatomy(capture.at("anatomy_source").get<std::string>(),
                                      hs::mix_hash(capture.at("seed").get<std::uint64_t>() + 105));
  const hs::HandRig rig(hs::load_hand_asset(*hand, *model), shape);
  hs::JointAngles requested;
  const json& asked = capture.at("requested_angles_deg");
  const json& stored = capture.at("truth_angles_deg");
  for (int fi = 0; fi < hs::kFingerCount; ++fi) {
    const auto finger = static_cast<hs::Finger>(fi);
    const json& a = asked.at(std::string(hs::finger_name(finger)));
    for (int s = 0; s < hs::kJointsPerFinger; ++s) {
      requested.flexion[fi][s] = a.at(std::string(hs::joint_slot_name(finger, s))).get<double>();
    }
    requested.abduction[fi] = a.at("abduction").get<double>();
  }
  const hs::PosedHand posed = rig.pose(requested);
  const hs::JointAngles truth = rig.measure(posed);
  // The bind pose only for a goniometer zeroed there.
  std::optional<hs::PosedHand> bind;
  std::optional<hs::JointAngles> bind_truth;
  if (at_zero) {
    bind = rig.pose(rig.bind_angles());
    bind_truth = rig.measure(*bind);
  }
  const std::string name = subject.filename().string();
  for (int fi = 0; fi < hs::kFingerCount; ++fi) {
    const auto finger = static_cast<hs::Finger>(fi);
    const json& t = stored.at(std::string(hs::finger_name(finger)));
    for (int s = 0; s < hs::kJointsPerFinger; ++s) {
      const std::string joint(hs::joint_slot_name(finger, s));
      if (std::abs(t.at(joint).get<double>() - truth.flexion[fi][s]) > 1e-6) {
        throw hs::UsageError("re-posed truth differs from the capture's at " + joint, file.string());
      }
      double angle = truth.flexion[fi][s];
      if (fi > 0 && s == 0) {
        const auto skin = skin_mcp_deg(rig, at_zero ? *bind : posed, finger);
        if (!skin) throw hs::UsageError("too few skin hits at the MCP", file.string());
        angle = at_zero ? truth.flexion[fi][s] - (bind_truth->flexion[fi][s] - *skin) : *skin;
      }
      std::printf("%s,%s,%s,%s,%.4f\n", name.c_str(), capture.at("hand").get<std::string>().c_str(),
                  std::string(hs::finger_name(finger)).c_str(), joint.c_str(), angle);
    }
  }
}

// The truth of every subject of `dir` with the finger MCPs read on the skin, as truth_angles.csv.
int skin_truth(const std::filesystem::path& dir, bool at_zero) {
  namespace fs = std::filesystem;
  std::vector<fs::path> subjects;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (fs::exists(e.path() / "truth" / "capture.json")) subjects.push_back(e.path());
  }
  if (subjects.empty()) throw hs::UsageError("no subject with truth/capture.json in " + dir.string(), "--cohort");
  std::sort(subjects.begin(), subjects.end());
  std::printf("subject,hand,finger,joint,angle_deg\n");
  for (const fs::path& subject : subjects) {
    const fs::path file = subject / "truth" / "capture.json";
    try {
      print_skin_truth(subject, file, at_zero);
    } catch (const nlohmann::json::exception& e) {
      throw hs::UsageError(std::string("malformed capture: ") + e.what(), file.string());
    }
  }
  return 0;
}

int run(int argc, char** argv) {
  int subjects = 4;
  double spread = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--subjects" && i + 1 < argc) {
      subjects = static_cast<int>(number(argv[++i], arg));
    } else if (arg == "--cohort" && i + 1 < argc) {
      const std::filesystem::path dir = argv[++i];
      const bool at_zero = i + 1 < argc && std::string(argv[i + 1]) == "--at-bind";
      return skin_truth(dir, at_zero);
    } else if (arg == "--spread" && i + 1 < argc) {
      spread = number(argv[++i], arg);
    } else {
      throw hs::UsageError("usage: bench_skin_goniometer [--subjects N] [--spread DEG] | --cohort DIR [--at-bind]", arg);
    }
  }
  if (subjects < 1) throw hs::UsageError("needs at least one subject", "--subjects");
  if (!(spread >= 0 && spread <= 45)) throw hs::UsageError("needs a spread from 0 to 45 degrees", "--spread");
  const std::vector<std::string> poses = {"extended", "rest",     "hyperextended", "opposition", "isolated",
                                          "hook",     "tabletop", "claw",          "fist"};
  std::printf("| model | pose | fingers | truth - skin: mean (SD) | angle code - skin: mean (SD) |\n");
  std::printf("| --- | --- | --- | --- | --- |\n");
  for (hs::HandMesh model : {hs::HandMesh::kWebXR, hs::HandMesh::kMakeHuman}) {
    Stat all_truth, all_code;
    for (const std::string& pose : poses) {
      Stat truth_minus_skin, code_minus_skin;
      for (hs::Handedness hand : {hs::Handedness::kLeft, hs::Handedness::kRight}) {
        for (int s = 0; s < subjects; ++s) {
          hs::SubjectShape shape;
          shape.anatomy = hs::resolve_anatomy("random", 500 + s);
          const hs::HandRig rig(hs::load_hand_asset(hand, model), shape);
          const hs::JointAngles asked = hs::pose_family(pose, 700 + s, spread, rig.bind_angles());
          const hs::PosedHand posed = rig.pose(asked);
          const hs::JointAngles truth = rig.measure(posed);
          hs::HandLandmarks3 points;
          for (int l = 0; l < hs::kNumLandmarks; ++l) points[l] = posed.joints[hs::rig_joint_of_landmark(l)];
          for (int fi = 1; fi < hs::kFingerCount; ++fi) {
            const auto finger = static_cast<hs::Finger>(fi);
            const auto code = hs::joint_angle_deg(points, {finger, hs::Joint::kMCP},
                                                  hs::AngleDefinition::kAnatomical, hand);
            const auto skin_reading = skin_mcp_deg(rig, posed, finger);
            if (!skin_reading || !code) continue;
            const double skin = *skin_reading;
            truth_minus_skin.add(truth.flexion[fi][0] - skin);
            code_minus_skin.add(*code - skin);
            all_truth.add(truth.flexion[fi][0] - skin);
            all_code.add(*code - skin);
          }
        }
      }
      std::printf("| %s | %s | %d | %+.1f (%.1f) | %+.1f (%.1f) |\n", std::string(hs::hand_mesh_name(model)).c_str(),
                  pose.c_str(), truth_minus_skin.n, truth_minus_skin.mean(), truth_minus_skin.sd(),
                  code_minus_skin.mean(), code_minus_skin.sd());
    }
    std::printf("| %s | all | %d | %+.1f (%.1f) | %+.1f (%.1f) |\n", std::string(hs::hand_mesh_name(model)).c_str(),
                all_truth.n, all_truth.mean(), all_truth.sd(), all_code.mean(), all_code.sd());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hs::bench::bench_main("bench_skin_goniometer", run, argc, argv); }
