// A subject's hand proportions, relative to the WebXR rig: the length of every metacarpal and
// phalanx, the girth of every finger segment, the palm's width and thickness. HandRig applies
// them to the bind skeleton and its skin (synth/rig.h); the truth joints follow the new skeleton.
//
// Random anatomies are drawn around the rig from published anthropometry (anatomy.cc cites the
// sources and the spreads), independently per bone, after the overall size (SubjectShape::scale).
//
// Anatomy file (JSON; anything left out stays 1, i.e. as modelled):
//   {"bone_length": {"index": [1.0, 1.05, 0.97, 1.0], "thumb": [1.0, 0.95, 1.02]},
//    "girth": {"small": [1, 0.9, 0.9, 0.9]}, "palm_width": 1.04, "palm_thickness": 0.95}
// Bones per finger, proximal first: thumb metacarpal, proximal, distal; the others metacarpal,
// proximal, middle, distal. Every factor must lie in kAnatomyFactorRange; out of range values,
// unknown keys and non-numbers are an hs::Error naming the file and the key.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "handsplatter/synth/hand_asset.h"

namespace hs {

constexpr int kMaxBonesPerFinger = 4;
int bone_count(Finger finger);  // 3 for the thumb, 4 for the others

struct AnatomyFactorRange {
  double min, max;
};
inline constexpr AnatomyFactorRange kAnatomyFactorRange{0.6, 1.5};
inline constexpr double kWideLength = 0.25;

struct HandAnatomy {
  // [finger][bone], 1 = the rig's; the thumb's fourth entry is unused and stays 1.
  std::array<std::array<double, kMaxBonesPerFinger>, kFingerCount> bone_length;
  // Radius of the skin about each bone's axis; the metacarpals' entries are unused (the palm's
  // width and thickness shape the palm).
  std::array<std::array<double, kMaxBonesPerFinger>, kFingerCount> girth;
  double palm_width = 1.0;      // across the metacarpals (radial-ulnar)
  double palm_thickness = 1.0;  // palmar-dorsal
  HandAnatomy();
  bool is_identity() const;
};

enum class AnatomyPopulation { kAdult, kChild, kWide };

// Independent draws of every factor around 1 with the published spreads; kChild also thickens
// the fingers relative to their length as children's are. kWide is training data, not a
// population: an adult's draw with each bone's length times a factor uniform within
// kWideLength of 1 (five or more times the published spread), one factor per kind of bone
// shared by the four fingers and one per thumb bone, so that no ratio between the bones along a
// digit tells a landmark network where a joint lies and it has to find the joint in the image.
HandAnatomy random_anatomy(std::uint64_t seed, AnatomyPopulation population);

// The named anatomies: "default" (the rig), "random", "child" (random with children's
// proportions) and "wide" (AnatomyPopulation::kWide); nullopt for any other name. `seed` is used
// by the random choices.
std::optional<HandAnatomy> named_anatomy(std::string_view name, std::uint64_t seed);

// A named anatomy or a .json file.
HandAnatomy resolve_anatomy(std::string_view spec, std::uint64_t seed);

HandAnatomy parse_anatomy_json(const std::string& text, const std::string& where);
nlohmann::json anatomy_to_json(const HandAnatomy& anatomy);

// hs::Error naming `where` and the factor when one is outside kAnatomyFactorRange or NaN.
void check_anatomy(const HandAnatomy& anatomy, const std::string& where);

}  // namespace hs
