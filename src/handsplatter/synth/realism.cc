#include "handsplatter/synth/realism.h"

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "handsplatter/core/error.h"
#include "handsplatter/synth/noise.h"

namespace hs {
namespace {

// A phone's sensor and lens as its EXIF names them; the focal range is the capture's.
struct PhoneModel {
  const char* make;
  const char* model;
};
constexpr std::array<PhoneModel, 4> kPhones = {{{"Apple", "iPhone 13"},
                                                {"samsung", "SM-S911B"},
                                                {"Google", "Pixel 7"},
                                                {"motorola", "moto g(30)"}}};

Eigen::Vector3d srgb8(double r, double g, double b) {
  auto lin = [](double c) {
    c /= 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  return {lin(r), lin(g), lin(b)};
}

}  // namespace

Realism parse_realism(std::string_view spec) {
  if (spec == "studio") return {};
  if (spec == "clinic") return {true, true, true, true};
  Realism r;
  std::stringstream in{std::string(spec)};
  std::string item;
  bool any = false;
  while (std::getline(in, item, ',')) {
    any = true;
    if (item == "handheld") r.handheld = true;
    else if (item == "phone") r.phone = true;
    else if (item == "tremor") r.tremor = true;
    else if (item == "setting") r.setting = true;
    else {
      throw UsageError("unknown realism '" + item +
                           "' (expected studio, clinic, or a comma-separated list of handheld, "
                           "phone, tremor, setting)",
                       "realism");
    }
  }
  if (!any) throw UsageError("the realism needs a value (studio, clinic or a list)", "realism");
  return r;
}

std::string realism_name(const Realism& r) {
  if (r == Realism{}) return "studio";
  if (r == Realism{true, true, true, true}) return "clinic";
  std::string out;
  auto add = [&](bool on, const char* name) {
    if (!on) return;
    if (!out.empty()) out += ",";
    out += name;
  };
  add(r.handheld, "handheld");
  add(r.phone, "phone");
  add(r.tremor, "tremor");
  add(r.setting, "setting");
  return out;
}

CaptureConditions draw_capture_conditions(const Realism& realism, const ArcOptions& base_arc,
                                          double base_noise, std::uint64_t capture_seed) {
  CaptureConditions c;
  c.realism = realism;
  c.arc = base_arc;
  c.noise_sigma = base_noise;
  c.setting.seed = capture_seed;
  // Each factor draws from its own stream, so turning one on leaves the others' draws alone.
  std::mt19937_64 path_rng(mix_hash(capture_seed + 201)), phone_rng(mix_hash(capture_seed + 202)),
      tremor_rng(mix_hash(capture_seed + 203)), setting_rng(mix_hash(capture_seed + 204));
  auto uniform = [](std::mt19937_64& rng, double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  auto chance = [&](std::mt19937_64& rng, double p) { return uniform(rng, 0, 1) < p; };
  if (realism.handheld) {
    // A person walking round a table with a phone at arm's length.
    c.arc.distance_jitter = 0.15;
    c.arc.height_jitter_mm = 30.0;
    c.arc.aim_jitter_mm = 0.0;
    c.arc.aim_jitter_deg = 5.0;
    c.arc.roll_jitter_deg = 5.0;
    c.arc.spacing_jitter = 0.4;
    c.arc.repeated_views = base_arc.views >= 12 ? 2 : 0;
    c.arc.upright = true;
  }
  if (realism.phone) {
    // Main (26 mm) to 2x (52 mm) lenses; a wider lens is a phone held closer, so the hand fills
    // about the same part of the frame.
    c.arc.focal_35mm = uniform(phone_rng, 26.0, 52.0);
    c.arc.distance_mm = base_arc.distance_mm * c.arc.focal_35mm / 26.0;
    c.arc.radial_k = uniform(phone_rng, -0.04, 0.04);
    c.noise_sigma = uniform(phone_rng, 1.5, 4.0);
    c.jpeg = true;
    c.jpeg_quality = static_cast<int>(uniform(phone_rng, 85, 96));
    const PhoneModel& phone = kPhones[static_cast<std::size_t>(uniform(phone_rng, 0, kPhones.size())) % kPhones.size()];
    c.camera_make = phone.make;
    c.camera_model = phone.model;
  }
  if (realism.setting) {
    const double kind = uniform(setting_rng, 0, 1);
    c.setting.background = kind < 0.25   ? Background::kWood
                           : kind < 0.42 ? Background::kWhite
                           : kind < 0.55 ? Background::kBlue
                           : kind < 0.67 ? Background::kGreen
                           : kind < 0.82 ? Background::kTowel
                                         : Background::kClutter;
    if (c.setting.background == Background::kClutter) {
      // A phone, a pen, a tape roll's box, a bottle's box: beyond the fingertips or beside the
      // forearm, never over the hand.
      const int n = 3 + static_cast<int>(uniform(setting_rng, 0, 3));
      const std::array<Eigen::Vector3d, 4> sizes = {Eigen::Vector3d(150, 72, 8), Eigen::Vector3d(140, 9, 9),
                                                    Eigen::Vector3d(60, 45, 30), Eigen::Vector3d(55, 55, 24)};
      const std::array<Eigen::Vector3d, 5> colours = {srgb8(30, 30, 35), srgb8(200, 40, 40), srgb8(40, 90, 180),
                                                      srgb8(230, 200, 60), srgb8(235, 235, 230)};
      for (int i = 0; i < n; ++i) {
        Prop p;
        const double side = i % 2 == 0 ? 1.0 : -1.0;
        const double x = i < 2 ? side * uniform(setting_rng, 170, 260) : uniform(setting_rng, -250, 250);
        const double y = (i % 2 == 0 ? 1.0 : -1.0) * uniform(setting_rng, i < 2 ? 40 : 190, i < 2 ? 160 : 280);
        p.centre = {x, y};
        p.size = sizes[static_cast<std::size_t>(i) % sizes.size()];
        p.yaw_deg = uniform(setting_rng, 0, 180);
        p.albedo = colours[static_cast<std::size_t>(uniform(setting_rng, 0, colours.size())) % colours.size()];
        c.setting.props.push_back(p);
      }
    }
    if (chance(setting_rng, 0.6)) {
      // A sleeve or a cuff: a jumper, a shirt, scrubs, a white coat.
      c.setting.sleeve_from_mm = uniform(setting_rng, 35, 90);
      const std::array<Eigen::Vector3d, 5> cloth = {srgb8(40, 50, 80), srgb8(120, 120, 125), srgb8(235, 235, 232),
                                                    srgb8(70, 130, 120), srgb8(140, 40, 50)};
      c.setting.sleeve_albedo = cloth[static_cast<std::size_t>(uniform(setting_rng, 0, cloth.size())) % cloth.size()];
    }
    if (chance(setting_rng, 0.5)) {
      // Daylight from a window to one side: a large, low, bluish source, a brighter sky.
      const double azimuth = uniform(setting_rng, 0, 2 * std::numbers::pi);
      c.setting.lighting = "window";
      c.setting.light.position = Eigen::Vector3d(900 * std::cos(azimuth), 900 * std::sin(azimuth),
                                                 uniform(setting_rng, 300, 600));
      c.setting.light.radius_mm = 600.0;
      c.setting.light.colour = Eigen::Vector3d(0.70, 0.76, 0.86) * uniform(setting_rng, 0.9, 1.3);
      c.setting.light.sky = Eigen::Vector3d(0.40, 0.46, 0.56);
      c.setting.light.horizon = Eigen::Vector3d(0.30, 0.31, 0.33);
    } else {
      // A ceiling panel somewhere above, warmer or cooler.
      c.setting.lighting = "ceiling";
      c.setting.light.position = Eigen::Vector3d(uniform(setting_rng, -400, 400),
                                                 uniform(setting_rng, -400, 400), uniform(setting_rng, 600, 900));
      const double warmth = uniform(setting_rng, -1, 1);
      c.setting.light.colour = Eigen::Vector3d(0.78 + 0.05 * warmth, 0.74, 0.68 - 0.06 * warmth) *
                               uniform(setting_rng, 0.85, 1.2);
    }
  }
  const int views = base_arc.views;
  c.views.resize(views);
  // The hand's drift: a random walk in the table plane, centred so the mean pose is the truth.
  Eigen::Vector2d walk = Eigen::Vector2d::Zero();
  double yaw = 0;
  for (int i = 0; i < views; ++i) {
    ViewConditions& v = c.views[i];
    if (realism.phone) {
      std::normal_distribution<double> gauss(0.0, 1.0);
      v.exposure = std::exp2(0.25 * gauss(phone_rng));
      v.white_balance = Eigen::Vector3d(1.0 + 0.04 * gauss(phone_rng), 1.0, 1.0 + 0.04 * gauss(phone_rng));
      if (chance(phone_rng, 0.12)) v.defocus_sigma_px = uniform(phone_rng, 1.0, 2.5) * base_arc.width / 1280.0;
      if (chance(phone_rng, 0.12)) {
        v.motion_blur_px = uniform(phone_rng, 3.0, 9.0) * base_arc.width / 1280.0;
        v.motion_blur_angle_deg = uniform(phone_rng, 0, 180);
      }
      // Phones store the sensor's pixels and tag how to turn them: upside down (3) or a quarter
      // turn either way (6, 8) now and then.
      const double o = uniform(phone_rng, 0, 1);
      v.exif_orientation = o < 0.8 ? 1 : o < 0.9 ? 3 : o < 0.95 ? 6 : 8;
    }
    if (realism.tremor) {
      std::normal_distribution<double> gauss(0.0, 1.0);
      for (int f = 0; f < kFingerCount; ++f) {
        for (int s = 0; s < kJointsPerFinger; ++s) v.pose_offset.flexion[f][s] = 0.8 * gauss(tremor_rng);
        v.pose_offset.abduction[f] = 0.4 * gauss(tremor_rng);
      }
      walk += Eigen::Vector2d(0.6 * gauss(tremor_rng), 0.6 * gauss(tremor_rng));
      yaw += 0.15 * gauss(tremor_rng);
      v.drift_mm = walk;
      v.drift_yaw_deg = yaw;
    }
  }
  if (realism.tremor && views > 0) {
    JointAngles mean;
    Eigen::Vector2d mean_drift = Eigen::Vector2d::Zero();
    double mean_yaw = 0;
    for (const ViewConditions& v : c.views) {
      for (int f = 0; f < kFingerCount; ++f) {
        for (int s = 0; s < kJointsPerFinger; ++s) mean.flexion[f][s] += v.pose_offset.flexion[f][s] / views;
        mean.abduction[f] += v.pose_offset.abduction[f] / views;
      }
      mean_drift += v.drift_mm / views;
      mean_yaw += v.drift_yaw_deg / views;
    }
    for (ViewConditions& v : c.views) {
      for (int f = 0; f < kFingerCount; ++f) {
        for (int s = 0; s < kJointsPerFinger; ++s) v.pose_offset.flexion[f][s] -= mean.flexion[f][s];
        v.pose_offset.abduction[f] -= mean.abduction[f];
      }
      v.drift_mm -= mean_drift;
      v.drift_yaw_deg -= mean_yaw;
    }
  }
  return c;
}

nlohmann::json conditions_to_json(const CaptureConditions& c) {
  using nlohmann::json;
  auto vec = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
  json out;
  out["realism"] = realism_name(c.realism);
  out["noise_sigma"] = c.noise_sigma;
  out["format"] = c.jpeg ? "jpeg" : "png";
  if (c.jpeg) {
    out["jpeg_quality"] = c.jpeg_quality;
    out["exif"] = {{"make", c.camera_make}, {"model", c.camera_model}};
  }
  const Light& l = c.setting.light;
  json props = json::array();
  for (const Prop& p : c.setting.props) {
    props.push_back({{"centre_mm", {p.centre.x(), p.centre.y()}}, {"size_mm", vec(p.size)},
                     {"yaw_deg", p.yaw_deg}, {"albedo", vec(p.albedo)}});
  }
  out["setting"] = {{"background", std::string(background_name(c.setting.background))},
                    {"lighting", c.setting.lighting},
                    {"light", {{"position_mm", vec(l.position)}, {"radius_mm", l.radius_mm},
                               {"colour", vec(l.colour)}, {"sky", vec(l.sky)}, {"horizon", vec(l.horizon)}}},
                    {"props", props},
                    {"sleeve_from_mm", c.setting.sleeve_from_mm < 0 ? json(nullptr) : json(c.setting.sleeve_from_mm)},
                    {"sleeve_albedo", vec(c.setting.sleeve_albedo)}};
  json views = json::array();
  for (const ViewConditions& v : c.views) {
    views.push_back({{"exposure", v.exposure}, {"white_balance", vec(v.white_balance)},
                     {"defocus_sigma_px", v.defocus_sigma_px}, {"motion_blur_px", v.motion_blur_px},
                     {"motion_blur_angle_deg", v.motion_blur_angle_deg},
                     {"exif_orientation", v.exif_orientation},
                     {"drift_mm", {v.drift_mm.x(), v.drift_mm.y()}}, {"drift_yaw_deg", v.drift_yaw_deg}});
  }
  out["views"] = views;
  return out;
}

}  // namespace hs
