#include "handsplatter/synth/pose.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/synth/json_object.h"
#include "handsplatter/synth/noise.h"

namespace hs {
namespace {

std::string joint_label(Finger finger, int slot) {
  return std::string(finger_name(finger)) + " " + std::string(joint_slot_name(finger, slot));
}

// Normal active range of motion for random poses (AAOS-style figures, rounded inward).
JointLimit active_range(Finger finger, int slot) {
  if (finger == Finger::kThumb) {
    static constexpr std::array<JointLimit, 3> thumb = {{{-25, 10}, {0, 50}, {-5, 70}}};
    return thumb[slot];
  }
  static constexpr std::array<JointLimit, 3> finger_range = {{{0, 85}, {0, 100}, {0, 70}}};
  return finger_range[slot];
}

}  // namespace

JointLimit flexion_limit(Finger finger, int slot) {
  if (finger == Finger::kThumb) {
    static constexpr std::array<JointLimit, 3> thumb = {{{-45, 45}, {-40, 90}, {-45, 100}}};
    return thumb.at(slot);
  }
  static constexpr std::array<JointLimit, 3> other = {{{-60, 110}, {-30, 130}, {-45, 100}}};
  return other.at(slot);
}

JointLimit abduction_limit(Finger finger) {
  return finger == Finger::kThumb ? JointLimit{-10, 80} : JointLimit{-35, 35};
}

const std::vector<std::string>& pose_names() {
  static const std::vector<std::string> names = {"extended", "rest", "fist", "hook", "tabletop",
                                                 "claw", "isolated", "opposition", "hyperextended",
                                                 "random"};
  return names;
}

bool is_named_pose(std::string_view name) {
  return name == "rest" || name == "extended" || name == "hook" || name == "fist" ||
         name == "tabletop" || name == "claw" || name == "isolated" || name == "opposition";
}

// Definitions follow the tendon-gliding positions (Wehbe 1987, Am J Occup Ther 41:164: straight
// hand, hook fist, full fist, straight fist, tabletop) and the intrinsic-plus / intrinsic-minus
// positions of hand surgery texts, inside the normal active ranges (Hume et al. 1990, J Hand
// Surg Am 15:240; Eaton's MCP 0/90 with up to 45 of hyperextension, PIP 0/100, DIP 0/80).
JointAngles named_pose(std::string_view name, const JointAngles& bind, Finger isolated_finger) {
  JointAngles a = bind;
  auto fingers = [&](std::array<double, 4> mcp, std::array<double, 4> pip,
                     std::array<double, 4> dip) {
    for (int f = 1; f < kFingerCount; ++f) {
      a.flexion[f] = {mcp[f - 1], pip[f - 1], dip[f - 1]};
    }
  };
  if (name == "rest") {
    // A relaxed hand lying on its side: flexion grows from index to small (the resting cascade).
    fingers({20, 26, 32, 38}, {28, 34, 40, 45}, {10, 12, 14, 16});
    a.flexion[0] = {bind.flexion[0][0], 15, 12};
  } else if (name == "extended") {
    fingers({0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0});
    a.flexion[0] = {bind.flexion[0][0], 0, 0};
  } else if (name == "hook") {
    fingers({0, 0, 0, 0}, {90, 92, 94, 95}, {65, 65, 65, 65});
    a.flexion[0] = {bind.flexion[0][0], 20, 20};
  } else if (name == "fist") {
    fingers({85, 88, 90, 92}, {100, 102, 104, 104}, {60, 60, 60, 60});
    a.flexion[0] = {15, 45, 40};
    a.abduction[0] = 20;
    for (int f = 1; f < kFingerCount; ++f) a.abduction[f] = 0;
  } else if (name == "tabletop") {
    fingers({85, 85, 85, 85}, {0, 0, 0, 0}, {0, 0, 0, 0});
    a.flexion[0] = {bind.flexion[0][0], 10, 5};
  } else if (name == "claw") {
    fingers({-20, -20, -22, -25}, {70, 75, 80, 85}, {40, 45, 45, 50});
    a.flexion[0] = {bind.flexion[0][0], -5, 30};
  } else if (name == "isolated") {
    fingers({0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0});
    a.flexion[0] = {bind.flexion[0][0], 0, 0};
    if (isolated_finger == Finger::kThumb) isolated_finger = Finger::kIndex;
    a.flexion[static_cast<int>(isolated_finger)] = {80, 95, 60};
  } else if (name == "opposition") {
    // The thumb tip toward the small finger's base: palmar abduction with flexion across the
    // palm at the CMC, MCP 20-40, IP 10-30 (Kapandji's opposition test, stage 8-10).
    fingers({15, 20, 25, 30}, {20, 25, 30, 35}, {5, 8, 10, 12});
    a.flexion[0] = {30, 35, 20};
    a.abduction[0] = 45;
  } else {
    throw UsageError("unknown pose '" + std::string(name) +
                         "' (expected extended, rest, fist, hook, tabletop, claw, isolated, "
                         "opposition, hyperextended, random or a .json file)",
                     "pose");
  }
  return a;
}

JointAngles pose_family(std::string_view name, std::uint64_t seed, double spread_deg,
                        const JointAngles& bind, Finger* isolated_finger) {
  const Finger isolated = static_cast<Finger>(1 + mix_hash(seed + 103) % 4);
  if (isolated_finger) *isolated_finger = isolated;
  JointAngles a = name == "random"          ? random_pose(mix_hash(seed + 101), bind)
                  : name == "hyperextended" ? hyperextended_pose(mix_hash(seed + 102), bind)
                                            : named_pose(name, bind, isolated);
  if (spread_deg <= 0) return a;
  std::mt19937_64 rng(mix_hash(seed + 104));
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto within = [](double v, JointLimit l) { return std::clamp(v, l.min, l.max); };
  for (int f = 0; f < kFingerCount; ++f) {
    const Finger finger = static_cast<Finger>(f);
    for (int s = 0; s < kJointsPerFinger; ++s) {
      a.flexion[f][s] = within(a.flexion[f][s] + spread_deg * gauss(rng), flexion_limit(finger, s));
    }
    a.abduction[f] = within(a.abduction[f] + 0.5 * spread_deg * gauss(rng), abduction_limit(finger));
  }
  return a;
}

JointAngles random_pose(std::uint64_t seed, const JointAngles& bind) {
  std::mt19937_64 rng(seed);
  JointAngles a = bind;
  for (int f = 0; f < kFingerCount; ++f) {
    for (int s = 0; s < kJointsPerFinger; ++s) {
      const JointLimit r = active_range(static_cast<Finger>(f), s);
      a.flexion[f][s] = std::uniform_real_distribution<double>(r.min, r.max)(rng);
    }
    const double spread = f == 0 ? 15.0 : 8.0;
    a.abduction[f] = bind.abduction[f] + std::uniform_real_distribution<double>(-spread, spread)(rng);
  }
  return a;
}

JointAngles hyperextended_pose(std::uint64_t seed, const JointAngles& bind) {
  std::mt19937_64 rng(seed);
  JointAngles a = named_pose("extended", bind);
  std::uniform_real_distribution<double> amount(5.0, 25.0);
  for (int f = 1; f < kFingerCount; ++f) {
    a.flexion[f][0] = -amount(rng);        // MCP hyperextension (a flat hand pressed back)
    a.flexion[f][2] = -0.5 * amount(rng);  // DIP
  }
  a.flexion[0][2] = -amount(rng);  // thumb IP
  return a;
}

void check_pose(const JointAngles& angles, const std::string& where) {
  for (int f = 0; f < kFingerCount; ++f) {
    const Finger finger = static_cast<Finger>(f);
    for (int s = 0; s < kJointsPerFinger; ++s) {
      const JointLimit l = flexion_limit(finger, s);
      const double v = angles.flexion[f][s];
      if (!(v >= l.min && v <= l.max)) {
        throw Error(joint_label(finger, s) + " flexion " + std::to_string(v) +
                        " deg is impossible (allowed " + std::to_string(l.min) + " to " +
                        std::to_string(l.max) + ")",
                    where);
      }
    }
    const JointLimit l = abduction_limit(finger);
    const double v = angles.abduction[f];
    if (!(v >= l.min && v <= l.max)) {
      throw Error(std::string(finger_name(finger)) + " abduction " + std::to_string(v) +
                      " deg is impossible (allowed " + std::to_string(l.min) + " to " +
                      std::to_string(l.max) + ")",
                  where);
    }
  }
}

JointAngles parse_pose_json(const std::string& text, const std::string& where,
                            const JointAngles& bind) {
  const nlohmann::json doc = synth_detail::parse_json_object(text, where, "pose");
  JointAngles a = bind;
  if (doc.contains("base")) {
    if (!doc["base"].is_string() || !is_named_pose(doc["base"].get<std::string>())) {
      throw Error("\"base\" must be one of extended, rest, fist, hook, tabletop, claw, isolated, "
                  "opposition",
                  where);
    }
    a = named_pose(doc["base"].get<std::string>(), bind);
  }
  for (const auto& [key, value] : doc.items()) {
    if (key == "base") continue;
    const std::optional<Finger> finger = finger_from_name(key);
    if (!finger) throw Error("unknown key \"" + key + "\" (expected a finger name or base)", where);
    if (!value.is_object()) throw Error("\"" + key + "\" must be an object of angles", where);
    const int f = static_cast<int>(*finger);
    for (const auto& [joint, angle] : value.items()) {
      if (!angle.is_number()) {
        throw Error("\"" + key + "." + joint + "\" must be a number of degrees", where);
      }
      const double deg = angle.get<double>();
      if (joint == "abduction") {
        a.abduction[f] = deg;
        continue;
      }
      int slot = -1;
      for (int s = 0; s < kJointsPerFinger; ++s) {
        if (joint == joint_slot_name(*finger, s)) slot = s;
      }
      if (slot < 0) {
        throw Error("\"" + key + "\" has no joint \"" + joint + "\"", where);
      }
      a.flexion[f][slot] = deg;
    }
  }
  check_pose(a, where);
  return a;
}

JointAngles read_pose_file(const std::filesystem::path& path, const JointAngles& bind) {
  return parse_pose_json(read_file(path), path.string(), bind);
}

}  // namespace hs
