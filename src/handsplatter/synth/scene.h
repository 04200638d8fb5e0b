// The synthetic capture's world: a posed, smoothed hand lying on a table on its ulnar side (the
// paper's protocol), and the cameras of a 180-degree arc around the hand's long axis.
//
// World frame (millimetres): the table top is the plane z = 0, z up; the hand's long axis
// (wrist -> middle MCP) runs along +x, its radial side points up (+z), so its palm faces +y or
// -y depending on the hand. Cameras are COLMAP's: cam_from_world, x right, y down, z forward;
// pixel centres at +0.5 (core/camera.h).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "handsplatter/core/camera.h"
#include "handsplatter/core/rigid3.h"
#include "handsplatter/synth/rig.h"

namespace hs {

// What lies around the hand and lights it (synth/realism.h draws these; the defaults are the
// studio's).
enum class Background { kWood, kWhite, kBlue, kGreen, kTowel, kClutter };
std::string_view background_name(Background background);

struct Light {  // a spherical area light and the room's dome, linear radiance
  Eigen::Vector3d position{-200.0, -150.0, 700.0};
  double radius_mm = 400.0;
  Eigen::Vector3d colour{0.78, 0.74, 0.68};
  Eigen::Vector3d sky{0.42, 0.44, 0.48}, horizon{0.36, 0.34, 0.31};
};

struct Prop {  // a box standing on the table: a phone, a pen, a tape roll's box
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // world x, y
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    // mm, before the turn about z
  double yaw_deg = 0.0;
  Eigen::Vector3d albedo = Eigen::Vector3d::Constant(0.5);
};

struct SceneSetting {
  Background background = Background::kWood;
  std::string lighting = "ceiling";  // the name of `light`, for the record
  Light light;
  std::vector<Prop> props;
  // A sleeve over the forearm from this far proximal of the wrist joint (negative: none).
  double sleeve_from_mm = -1.0;
  Eigen::Vector3d sleeve_albedo = Eigen::Vector3d::Constant(0.3);
  std::uint64_t seed = 0;  // the table's texture
};

struct HandScene {
  Handedness hand = Handedness::kLeft;
  int skin_tone = 3;  // 1 very light .. 6 very dark
  std::uint64_t seed = 0;
  Eigen::Isometry3d world_from_rig = Eigen::Isometry3d::Identity();
  std::array<Eigen::Vector3d, kRigJointCount> joints;  // posed, world mm
  // The smoothed posed surface and the forearm (synth/forearm.h) after it, world mm; [V]
  // vertices, normals, and each vertex's place on the shaped bind pose (rig frame), where skin
  // details (nails, creases) are defined.
  std::vector<Eigen::Vector3f> vertices, normals, bind_positions;
  std::vector<std::array<std::uint32_t, 3>> faces;
  // The shaped bind skeleton and its palmar normal (rig frame), for the skin details.
  std::array<Eigen::Vector3d, kRigJointCount> bind_joints;
  Eigen::Vector3d bind_palmar = Eigen::Vector3d::UnitX();
  Eigen::Vector3d palmar_world = Eigen::Vector3d::UnitY();  // horizontal, unit
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();         // of the posed joints, world
  double subject_scale = 1.0;
  SceneSetting setting;
  // The sleeve's tube (world mm), outside the hand: not in the hand mask.
  std::vector<Eigen::Vector3f> sleeve_vertices;
  std::vector<std::array<std::uint32_t, 3>> sleeve_faces;
};

// Poses, skins and subdivides the rig (`subdivision_levels` of Loop), then lays it on the table:
// centred over the origin, its lowest point just above the table top, unless `placement` (the
// world_from_rig of another pose of the same hand) is given, which is used as it is.
HandScene build_hand_scene(const HandRig& rig, const JointAngles& angles, int skin_tone,
                           int subdivision_levels, std::uint64_t seed,
                           const SceneSetting& setting = {},
                           const Eigen::Isometry3d* placement = nullptr);

// Moves the hand (skin, joints, forearm, sleeve; not the table or the props) rigidly in the world.
void move_hand(HandScene& scene, const Eigen::Isometry3d& motion);

struct ArcOptions {
  int views = 24;
  int width = 1280, height = 960;
  double focal_35mm = 26.0;     // phone main camera, 35 mm-equivalent (diagonal)
  double end_margin_deg = 5.0;  // the arc runs from margin to 180 - margin
  double distance_mm = 270.0;   // at subject scale 1
  double distance_jitter = 0.08;   // relative, uniform +-
  double height_jitter_mm = 12.0;  // uniform +-
  double roll_jitter_deg = 4.0;    // uniform +-
  double aim_jitter_mm = 6.0;      // uniform +- per axis
  double aim_jitter_deg = 0.0;     // uniform +-, of the viewing direction about the hand
  // Spacing along the arc: each view's place moves by up to this fraction of the even step.
  double spacing_jitter = 0.0;
  int repeated_views = 0;          // views taken a second time from nearly the same place
  double radial_k = 0.0;           // SIMPLE_RADIAL k (0: a PINHOLE camera)
  // Hold the phone upright (the table at the bottom of the picture) as a person walking round
  // the table does; otherwise image x runs along the hand's long axis in every view, so half
  // the arc is upside down.
  bool upright = false;
};

struct View {
  Camera camera;
  Rigid3 cam_from_world;
  double arc_deg = 0;  // 0 palmar, 90 over the top, 180 dorsal
};

std::vector<View> make_arc_views(const HandScene& scene, const ArcOptions& options,
                                 std::uint64_t seed);

// The pieces make_arc_views is built from, for a continuous sweep (synth/sweep.h): the camera
// of every view, one place's deviations from the ideal arc (each uniform within the options'
// half-widths), and the view at `arc` degrees with those deviations.
struct ArcJitter {
  double distance = 0;  // relative
  double height_mm = 0;
  Eigen::Vector3d aim_mm = Eigen::Vector3d::Zero();
  double aim_yaw_deg = 0, aim_pitch_deg = 0;
  double roll_deg = 0;
};
Camera arc_camera(const ArcOptions& options);
ArcJitter draw_arc_jitter(const ArcOptions& options, std::mt19937_64& rng);
View arc_view(const HandScene& scene, const ArcOptions& options, const Camera& camera, double arc,
              const ArcJitter& jitter);

}  // namespace hs
