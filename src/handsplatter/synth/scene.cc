#include "handsplatter/synth/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "handsplatter/synth/forearm.h"
#include "handsplatter/synth/subdivision.h"

namespace hs {
namespace {

// Long enough to leave every view of the arc (about 270 mm away, 70 degrees wide).
constexpr double kForearmLengthMm = 260.0;

std::vector<Eigen::Vector3f> vertex_normals(const std::vector<Eigen::Vector3f>& v,
                                            const std::vector<std::array<std::uint32_t, 3>>& f) {
  std::vector<Eigen::Vector3f> n(v.size(), Eigen::Vector3f::Zero());
  for (const auto& t : f) {
    // Area-weighted: the unnormalised cross product.
    const Eigen::Vector3f c = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
    for (int k = 0; k < 3; ++k) n[t[k]] += c;
  }
  for (auto& x : n) x.normalize();
  return n;
}

}  // namespace

std::string_view background_name(Background background) {
  switch (background) {
    case Background::kWood: return "wood";
    case Background::kWhite: return "white";
    case Background::kBlue: return "blue";
    case Background::kGreen: return "green";
    case Background::kTowel: return "towel";
    case Background::kClutter: return "clutter";
  }
  return "wood";
}

HandScene build_hand_scene(const HandRig& rig, const JointAngles& angles, int skin_tone,
                           int subdivision_levels, std::uint64_t seed, const SceneSetting& setting,
                           const Eigen::Isometry3d* placement) {
  const PosedHand posed = rig.pose(angles);
  HandScene scene;
  scene.hand = rig.bind().hand;
  scene.skin_tone = skin_tone;
  scene.seed = seed;
  scene.setting = setting;
  scene.subject_scale = rig.shape().scale;
  scene.bind_joints = rig.bind().bind_joints;
  scene.bind_palmar = rig.palmar_normal();

  // Rig -> world: long axis to +x, radial side up.
  const Eigen::Vector3d long_axis = (posed.joints[11] - posed.joints[0]).normalized();
  // The radial direction of the posed palm (the metacarpals do not move, so the bind one holds).
  const Eigen::Vector3d radial = rig.radial_direction();
  const Eigen::Vector3d up = (radial - radial.dot(long_axis) * long_axis).normalized();
  Eigen::Matrix3d rig_from_world_axes;
  rig_from_world_axes.col(0) = long_axis;
  rig_from_world_axes.col(1) = up.cross(long_axis);
  rig_from_world_axes.col(2) = up;
  scene.world_from_rig = Eigen::Isometry3d::Identity();
  scene.world_from_rig.linear() = rig_from_world_axes.transpose();

  const SubdivisionLevels levels =
      build_loop_subdivision(rig.bind().faces, rig.bind().vertices.size(), subdivision_levels);
  std::vector<Eigen::Vector3d> world(posed.vertices.size());
  for (std::size_t i = 0; i < world.size(); ++i) world[i] = scene.world_from_rig * posed.vertices[i];
  const std::vector<Eigen::Vector3d> smooth = levels.apply(world);
  const std::vector<Eigen::Vector3d> bind_smooth = levels.apply(rig.bind().vertices);

  Eigen::Vector3d shift;
  if (placement) {
    shift = placement->translation();
    scene.world_from_rig = *placement;
  } else {
    double min_z = smooth.front().z();
    for (const auto& v : smooth) min_z = std::min(min_z, v.z());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& j : posed.joints) mean += scene.world_from_rig * j;
    mean /= kRigJointCount;
    // Centred over the origin, its lowest point just above the table.
    shift = Eigen::Vector3d(-mean.x(), -mean.y(), kTableGapMm - min_z);
    scene.world_from_rig.pretranslate(shift);
  }

  scene.vertices.reserve(smooth.size());
  for (const auto& v : smooth) scene.vertices.push_back((v + shift).cast<float>());
  for (const auto& v : bind_smooth) scene.bind_positions.push_back(v.cast<float>());
  scene.faces = levels.faces();
  for (int j = 0; j < kRigJointCount; ++j) scene.joints[j] = scene.world_from_rig * posed.joints[j];
  append_forearm(scene, kForearmLengthMm * scene.subject_scale,
                 setting.sleeve_from_mm < 0 ? -1.0 : setting.sleeve_from_mm * scene.subject_scale);
  scene.normals = vertex_normals(scene.vertices, scene.faces);
  scene.centre = Eigen::Vector3d::Zero();
  for (const auto& j : scene.joints) scene.centre += j;
  scene.centre /= kRigJointCount;
  const Eigen::Vector3d palmar = scene.world_from_rig.linear() * rig.palmar_normal();
  scene.palmar_world = Eigen::Vector3d(0, palmar.y() >= 0 ? 1.0 : -1.0, 0);
  return scene;
}

void move_hand(HandScene& scene, const Eigen::Isometry3d& motion) {
  const Eigen::Matrix3f r = motion.linear().cast<float>();
  const Eigen::Vector3f t = motion.translation().cast<float>();
  for (auto& v : scene.vertices) v = r * v + t;
  for (auto& n : scene.normals) n = r * n;
  for (auto& v : scene.sleeve_vertices) v = r * v + t;
  for (auto& j : scene.joints) j = motion * j;
  scene.centre = motion * scene.centre;
  scene.world_from_rig = motion * scene.world_from_rig;
}

Camera arc_camera(const ArcOptions& options) {
  // 35 mm-equivalent focal length is quoted against the 43.27 mm diagonal of a 36 x 24 frame.
  const double diagonal_px = std::hypot(options.width, options.height);
  const double focal_px = diagonal_px * options.focal_35mm / std::hypot(36.0, 24.0);
  Camera camera = make_pinhole(focal_px, focal_px, 0.5 * options.width, 0.5 * options.height,
                               options.width, options.height);
  if (options.radial_k != 0.0) {
    camera.model = CameraModel::kSimpleRadial;
    camera.params = {focal_px, 0.5 * options.width, 0.5 * options.height, options.radial_k};
  }
  return camera;
}

ArcJitter draw_arc_jitter(const ArcOptions& options, std::mt19937_64& rng) {
  auto jitter = [&](double half_width) {
    return std::uniform_real_distribution<double>(-half_width, half_width)(rng);
  };
  ArcJitter j;
  j.distance = jitter(options.distance_jitter);
  j.height_mm = jitter(options.height_jitter_mm);
  // Drawn in the one expression the captures have always used, so a capture stays bit for bit.
  j.aim_mm = Eigen::Vector3d(jitter(options.aim_jitter_mm), jitter(options.aim_jitter_mm),
                             jitter(options.aim_jitter_mm));
  if (options.aim_jitter_deg > 0) {
    j.aim_yaw_deg = jitter(options.aim_jitter_deg);
    j.aim_pitch_deg = jitter(options.aim_jitter_deg);
  }
  j.roll_deg = jitter(options.roll_jitter_deg);
  return j;
}

View arc_view(const HandScene& scene, const ArcOptions& options, const Camera& camera, double arc,
              const ArcJitter& j) {
  const double kPiOver180 = std::numbers::pi / 180.0;
  const double alpha = arc * kPiOver180;
  const double distance = options.distance_mm * scene.subject_scale * (1.0 + j.distance);
  Eigen::Vector3d centre = scene.centre + distance * (std::cos(alpha) * scene.palmar_world +
                                                      std::sin(alpha) * Eigen::Vector3d::UnitZ());
  centre.z() += j.height_mm;
  centre.z() = std::max(centre.z(), 15.0);  // a phone lying on the table at worst
  Eigen::Vector3d target = scene.centre + j.aim_mm;
  if (j.aim_yaw_deg != 0 || j.aim_pitch_deg != 0) {
    // The hand off the image centre: the viewing direction turned by up to that angle.
    const double reach = (target - centre).norm();
    const Eigen::Vector3d f = (target - centre).normalized();
    Eigen::Vector3d side = f.cross(Eigen::Vector3d::UnitX());
    if (side.norm() < 1e-6) side = f.cross(Eigen::Vector3d::UnitY());
    side.normalize();
    const Eigen::Vector3d up = side.cross(f);
    target += reach * (std::tan(j.aim_yaw_deg * kPiOver180) * side +
                       std::tan(j.aim_pitch_deg * kPiOver180) * up);
  }
  // Image x along the hand's long axis (+x world), rolled by the jitter.
  const Eigen::Vector3d forward = (target - centre).normalized();
  Eigen::Vector3d right = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(forward) * forward;
  right.normalize();
  Eigen::Vector3d down = forward.cross(right);
  if (options.upright && down.z() > 0) {
    right = -right;
    down = -down;
  }
  const double roll = j.roll_deg * kPiOver180;
  const Eigen::Vector3d r2 = std::cos(roll) * right + std::sin(roll) * down;
  down = forward.cross(r2);
  Eigen::Matrix3d cam_from_world_r;
  cam_from_world_r.row(0) = r2;
  cam_from_world_r.row(1) = down;
  cam_from_world_r.row(2) = forward;
  View view;
  view.camera = camera;
  view.cam_from_world = Rigid3::from_matrix(cam_from_world_r, -cam_from_world_r * centre);
  view.arc_deg = arc;
  return view;
}

std::vector<View> make_arc_views(const HandScene& scene, const ArcOptions& options,
                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto jitter = [&](double half_width) {
    return std::uniform_real_distribution<double>(-half_width, half_width)(rng);
  };
  const Camera camera = arc_camera(options);
  const double kPiOver180 = std::numbers::pi / 180.0;
  auto view_at = [&](double arc) {
    return arc_view(scene, options, camera, arc, draw_arc_jitter(options, rng));
  };
  const int repeats = std::clamp(options.repeated_views, 0, std::max(0, options.views - 2));
  const int places = options.views - repeats;
  std::vector<double> arcs;
  for (int i = 0; i < places; ++i) {
    const double step = places == 1 ? 0.0 : 1.0 / (places - 1);
    double t = places == 1 ? 0.5 : i * step;
    if (options.spacing_jitter > 0 && i > 0 && i + 1 < places) {
      t += jitter(options.spacing_jitter) * step;
    }
    arcs.push_back(options.end_margin_deg + t * (180.0 - 2.0 * options.end_margin_deg));
  }
  // Which places are taken twice: distinct, drawn from the interior.
  std::vector<int> twice;
  for (int i = 1; i + 1 < places; ++i) twice.push_back(i);
  if (repeats > 0) std::shuffle(twice.begin(), twice.end(), rng);
  twice.resize(std::min<std::size_t>(twice.size(), static_cast<std::size_t>(repeats)));
  std::vector<View> views;
  for (int i = 0; i < places; ++i) {
    views.push_back(view_at(arcs[i]));
    if (std::find(twice.begin(), twice.end(), i) != twice.end()) {
      // The same place again a moment later: a few mm away, turned by up to half a degree.
      View again = views.back();
      const Eigen::Vector3d nudge(jitter(4.0), jitter(4.0), jitter(4.0));
      const Eigen::Vector3d axis = Eigen::Vector3d(jitter(1.0), jitter(1.0), jitter(1.0)).normalized();
      const Eigen::Matrix3d turn = Eigen::AngleAxisd(jitter(0.5) * kPiOver180, axis).toRotationMatrix();
      const Eigen::Matrix3d r = turn * again.cam_from_world.rotation.toRotationMatrix();
      const Eigen::Vector3d centre = camera_centre(again.cam_from_world) + nudge;
      again.cam_from_world = Rigid3::from_matrix(r, -r * centre);
      views.push_back(again);
    }
  }
  return views;
}

}  // namespace hs
