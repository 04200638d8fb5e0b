#include "handsplatter/synth/sweep.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

double catmull_rom(double p0, double p1, double p2, double p3, double f) {
  return 0.5 * (2 * p1 + (p2 - p0) * f + (2 * p0 - 5 * p1 + 4 * p2 - p3) * f * f +
                (3 * p1 - p0 - 3 * p2 + p3) * f * f * f);
}

// A value drawn once a second, joined smoothly: get(k) is keyframe k's, t in seconds.
template <class Get>
double smooth(const Get& get, int keyframes, double t) {
  const int k = std::clamp(static_cast<int>(std::floor(t)), 0, keyframes - 1);
  const double f = std::clamp(t - k, 0.0, 1.0);
  auto at = [&](int i) { return get(std::clamp(i, 0, keyframes - 1)); };
  return catmull_rom(at(k - 1), at(k), at(k + 1), at(k + 2), f);
}

struct Wave {
  double hz = 0, phase = 0;
};

}  // namespace

void SweepOptions::check() const {
  if (!(seconds >= 1 && seconds <= 120)) throw UsageError("a sweep lasts 1..120 seconds", "sweep seconds");
  if (!(fps >= 2 && fps <= 120)) throw UsageError("a video has 2..120 frames a second", "sweep fps");
  if (frames() > 3600) throw UsageError("a sweep has at most 3600 frames", "sweep seconds x fps");
  if (!(shutter_s >= 0 && shutter_s <= 1 / fps)) {
    throw UsageError("the exposure is 0 .. one frame's time", "sweep shutter");
  }
  if (!(readout_s >= 0 && readout_s <= 1 / fps)) {
    throw UsageError("the rolling shutter's readout is 0 .. one frame's time", "sweep readout");
  }
  if (!(shake_deg >= 0 && shake_deg <= 5)) throw UsageError("the shake is 0..5 degrees", "sweep shake");
  if (rotation_deg != 0 && rotation_deg != 90 && rotation_deg != 180 && rotation_deg != 270) {
    throw UsageError("a video's rotation is 0, 90, 180 or 270", "sweep rotation");
  }
}

int SweepOptions::frames() const { return static_cast<int>(std::lround(seconds * fps)); }

int sweep_keyframes(const SweepOptions& options) {
  return static_cast<int>(std::ceil(options.seconds)) + 2;
}

std::vector<SweepFrame> make_sweep(const HandScene& scene, const CaptureConditions& keyframes,
                                   const SweepOptions& options, std::uint64_t seed) {
  options.check();
  const ArcOptions& arc = keyframes.arc;
  const int k_count = static_cast<int>(keyframes.views.size());
  if (k_count < 2) throw Error("a sweep needs at least two keyframes", "make_sweep");
  std::mt19937_64 rng(seed);
  std::vector<ArcJitter> jitter;
  for (int k = 0; k < k_count; ++k) jitter.push_back(draw_arc_jitter(arc, rng));
  std::uniform_real_distribution<double> band(4.0, 11.0), turn(0.0, 2 * std::numbers::pi);
  std::array<std::array<Wave, 2>, 3> shake;  // yaw, pitch, roll
  for (auto& axis : shake) {
    for (Wave& w : axis) w = {band(rng), turn(rng)};
  }
  const Camera camera = arc_camera(arc);

  auto camera_at = [&](double t) {
    // Starts and ends at rest, twice the mean speed half way.
    const double u = std::clamp(t / options.seconds, 0.0, 1.0);
    const double s = u - std::sin(2 * std::numbers::pi * u) / (2 * std::numbers::pi);
    const double arc_deg = arc.end_margin_deg + s * (180.0 - 2.0 * arc.end_margin_deg);
    ArcJitter j;
    auto mix = [&](auto get) { return smooth([&](int k) { return get(jitter[k]); }, k_count, t); };
    j.distance = mix([](const ArcJitter& a) { return a.distance; });
    j.height_mm = mix([](const ArcJitter& a) { return a.height_mm; });
    for (int d = 0; d < 3; ++d) j.aim_mm[d] = mix([d](const ArcJitter& a) { return a.aim_mm[d]; });
    j.aim_yaw_deg = mix([](const ArcJitter& a) { return a.aim_yaw_deg; });
    j.aim_pitch_deg = mix([](const ArcJitter& a) { return a.aim_pitch_deg; });
    j.roll_deg = mix([](const ArcJitter& a) { return a.roll_deg; });
    View view = arc_view(scene, arc, camera, arc_deg, j);
    std::array<double, 3> a{};
    for (int d = 0; d < 3; ++d) {
      for (const Wave& w : shake[d]) a[d] += 0.5 * options.shake_deg * std::sin(2 * std::numbers::pi * w.hz * t + w.phase);
    }
    // The phone turns about itself: cam' = shake * cam.
    const Eigen::Quaterniond q(Eigen::AngleAxisd(a[2] * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(a[1] * std::numbers::pi / 180, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(a[0] * std::numbers::pi / 180, Eigen::Vector3d::UnitY()));
    view.cam_from_world = Rigid3(q, Eigen::Vector3d::Zero()) * view.cam_from_world;
    return view;
  };

  std::vector<SweepFrame> frames;
  const int n = options.frames();
  for (int i = 0; i < n; ++i) {
    SweepFrame frame;
    frame.time_s = i / options.fps;
    const double t = frame.time_s;
    frame.view = camera_at(t);
    frame.rows.first_row = camera_at(t - 0.5 * options.readout_s).cam_from_world;
    frame.rows.last_row = camera_at(t + 0.5 * options.readout_s).cam_from_world;
    auto mix = [&](auto get) {
      return smooth([&](int k) { return get(keyframes.views[k]); }, k_count, t);
    };
    ViewConditions& c = frame.conditions;
    c.exposure = mix([](const ViewConditions& v) { return v.exposure; });
    for (int d = 0; d < 3; ++d) {
      c.white_balance[d] = mix([d](const ViewConditions& v) { return v.white_balance[d]; });
    }
    for (int f = 0; f < kFingerCount; ++f) {
      for (int s = 0; s < kJointsPerFinger; ++s) {
        c.pose_offset.flexion[f][s] = mix([f, s](const ViewConditions& v) { return v.pose_offset.flexion[f][s]; });
      }
      c.pose_offset.abduction[f] = mix([f](const ViewConditions& v) { return v.pose_offset.abduction[f]; });
    }
    for (int d = 0; d < 2; ++d) c.drift_mm[d] = mix([d](const ViewConditions& v) { return v.drift_mm[d]; });
    c.drift_yaw_deg = mix([](const ViewConditions& v) { return v.drift_yaw_deg; });
    // The streak of the hand's centre while the frame is exposed.
    const Rigid3 open = camera_at(t - 0.5 * options.shutter_s).cam_from_world;
    const Rigid3 close = camera_at(t + 0.5 * options.shutter_s).cam_from_world;
    const Eigen::Vector2d streak =
        camera.img_from_cam(close * scene.centre) - camera.img_from_cam(open * scene.centre);
    c.motion_blur_px = streak.norm();
    c.motion_blur_angle_deg = std::atan2(streak.y(), streak.x()) * 180 / std::numbers::pi;
    frames.push_back(frame);
  }
  return frames;
}

}  // namespace hs
