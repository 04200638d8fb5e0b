#include "handsplatter/synth/anatomy.h"

#include <cmath>
#include <random>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/synth/json_object.h"

namespace hs {
namespace {

// Spread of each bone's length about the rig after the subject's overall size, as a relative SD.
// Segment lengths vary with a coefficient of variation of about 5-6% (metacarpals) to 7-10%
// (middle and distal phalanges) within a sex (Garn, Hertzog, Poznanski & Nagy 1972, Radiology
// 105:375, "Metacarpophalangeal length in the evaluation of skeletal malformation"; whole
// fingers 6-11% in Chatzioglou, Pinar & Govsa 2024, Anat Cell Biol 57:172) and correlate with
// hand length at about r = 0.6-0.9 (Garn's pattern profiles), so what is left once size is
// taken out is CV * sqrt(1 - r^2): about 3.5-5%. The thumb and the small finger vary most.
constexpr std::array<std::array<double, kMaxBonesPerFinger>, kFingerCount> kLengthSd = {{
    {0.050, 0.050, 0.050, 0},       // thumb: metacarpal, proximal, distal
    {0.035, 0.040, 0.050, 0.050},   // index
    {0.035, 0.040, 0.050, 0.050},   // middle
    {0.035, 0.040, 0.050, 0.050},   // ring
    {0.040, 0.045, 0.055, 0.055},   // small
}};
// Finger breadths at the joints vary by 5-6% (Pheasant & Haslegrave, Bodyspace, 3rd ed. 2006,
// hand tables), and a finger's taper only loosely follows its length or the other fingers'
// (Weinberg 2022, PLOS ONE 17:e0279202: r = 0.34-0.64 between fingers): girth is drawn per
// segment.
constexpr double kGirthSd = 0.055;
// Hand breadth across the metacarpals: SD 4-5 mm of 75-85 mm (Pheasant & Haslegrave 2006), part
// of it size; the breadth/length index differs by population and sex by 3% (Ibeachu et al. 2011,
// Asian J Med Sci 3:146). Hand thickness at the metacarpals: SD about 2 mm of 27-33 mm
// (Pheasant & Haslegrave 2006).
constexpr double kPalmWidthSd = 0.045;
constexpr double kPalmThicknessSd = 0.065;
// Children's fingers are thicker for their length: from age 3 to 10 finger length grows by 37%
// and girth by 24% (Ann Anat 2010;192:156-161, 160 children), so a 6-12 year old's fingers are
// about 8% thicker relative to an adult shape scaled to the same length. After age 5 length and
// breadth of the hand grow in proportion (Hall et al., Handbook of Physical Measurements, after
// Feingold & Bossert 1974), so the palm keeps the adult proportions.
constexpr double kChildGirth = 1.08;
// Draws are cut at 2.5 SD: a hand beyond that is a malformation, not a subject.
constexpr double kTruncateSd = 2.5;

std::string factor_label(Finger finger, int bone, const char* what) {
  return std::string(what) + "." + std::string(finger_name(finger)) + "[" + std::to_string(bone) + "]";
}

void check_factor(double v, const std::string& label, const std::string& where) {
  if (!(v >= kAnatomyFactorRange.min && v <= kAnatomyFactorRange.max)) {
    throw Error(label + " = " + std::to_string(v) + " is outside " +
                    std::to_string(kAnatomyFactorRange.min) + ".." +
                    std::to_string(kAnatomyFactorRange.max) + " of the model's",
                where);
  }
}

}  // namespace

int bone_count(Finger finger) { return finger == Finger::kThumb ? 3 : 4; }

HandAnatomy::HandAnatomy() {
  for (auto& f : bone_length) f.fill(1.0);
  for (auto& f : girth) f.fill(1.0);
}

bool HandAnatomy::is_identity() const {
  for (int f = 0; f < kFingerCount; ++f) {
    for (int b = 0; b < kMaxBonesPerFinger; ++b) {
      if (bone_length[f][b] != 1.0 || girth[f][b] != 1.0) return false;
    }
  }
  return palm_width == 1.0 && palm_thickness == 1.0;
}

HandAnatomy random_anatomy(std::uint64_t seed, AnatomyPopulation population) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto draw = [&](double sd) {
    double z = gauss(rng);
    while (std::abs(z) > kTruncateSd) z = gauss(rng);
    return 1.0 + sd * z;
  };
  // kWide: one factor per bone of the four fingers (their metacarpals, proximal phalanges, ...)
  // and one per thumb bone, on top of the published spread: the same bone of neighbouring
  // fingers scaled apart tears the web between them.
  std::array<std::array<double, kMaxBonesPerFinger>, 2> wide{};
  for (auto& digit : wide) digit.fill(1.0);
  if (population == AnatomyPopulation::kWide) {
    std::uniform_real_distribution<double> uniform(1.0 - kWideLength, 1.0 + kWideLength);
    for (auto& digit : wide) {
      for (double& factor : digit) factor = uniform(rng);
    }
  }
  HandAnatomy a;
  const double child = population == AnatomyPopulation::kChild ? kChildGirth : 1.0;
  for (int f = 0; f < kFingerCount; ++f) {
    const Finger finger = static_cast<Finger>(f);
    for (int b = 0; b < bone_count(finger); ++b) {
      a.bone_length[f][b] = wide[finger == Finger::kThumb ? 0 : 1][b] * draw(kLengthSd[f][b]);
      // The finger metacarpals' girth is the palm's; the thumb's metacarpal is a digit's.
      const bool palm = finger != Finger::kThumb && b == 0;
      a.girth[f][b] = palm ? 1.0 : child * draw(kGirthSd);
    }
  }
  a.palm_width = draw(kPalmWidthSd);
  a.palm_thickness = draw(kPalmThicknessSd);
  return a;
}

std::optional<HandAnatomy> named_anatomy(std::string_view name, std::uint64_t seed) {
  if (name == "default") return HandAnatomy{};
  if (name == "random") return random_anatomy(seed, AnatomyPopulation::kAdult);
  if (name == "child") return random_anatomy(seed, AnatomyPopulation::kChild);
  if (name == "wide") return random_anatomy(seed, AnatomyPopulation::kWide);
  return std::nullopt;
}

HandAnatomy resolve_anatomy(std::string_view spec, std::uint64_t seed) {
  if (std::optional<HandAnatomy> named = named_anatomy(spec, seed)) return *named;
  const std::filesystem::path path(spec);
  if (path.extension() == ".json") return parse_anatomy_json(read_file(path), path.string());
  throw UsageError("unknown anatomy '" + std::string(spec) +
                       "' (expected default, random, child, wide or a .json file)",
                   "anatomy");
}

HandAnatomy parse_anatomy_json(const std::string& text, const std::string& where) {
  const nlohmann::json doc = synth_detail::parse_json_object(text, where, "anatomy");
  HandAnatomy a;
  auto number = [&](const nlohmann::json& v, const std::string& key) {
    if (!v.is_number()) throw Error("\"" + key + "\" must be a number", where);
    return v.get<double>();
  };
  for (const auto& [key, value] : doc.items()) {
    if (key == "palm_width") {
      a.palm_width = number(value, key);
    } else if (key == "palm_thickness") {
      a.palm_thickness = number(value, key);
    } else if (key == "bone_length" || key == "girth") {
      if (!value.is_object()) throw Error("\"" + key + "\" must be an object of fingers", where);
      auto& table = key == "girth" ? a.girth : a.bone_length;
      for (const auto& [name, list] : value.items()) {
        const std::optional<Finger> finger = finger_from_name(name);
        if (!finger) throw Error("unknown finger \"" + name + "\" in \"" + key + "\"", where);
        const int n = bone_count(*finger);
        if (!list.is_array() || static_cast<int>(list.size()) != n) {
          throw Error("\"" + key + "." + name + "\" must be a list of " + std::to_string(n) +
                          " numbers (proximal bone first)",
                      where);
        }
        for (int b = 0; b < n; ++b) {
          table[static_cast<int>(*finger)][b] = number(list[b], key + "." + name);
        }
      }
    } else {
      throw Error("unknown key \"" + key +
                      "\" (expected bone_length, girth, palm_width, palm_thickness)",
                  where);
    }
  }
  check_anatomy(a, where);
  return a;
}

nlohmann::json anatomy_to_json(const HandAnatomy& a) {
  nlohmann::json lengths = nlohmann::json::object(), girths = nlohmann::json::object();
  for (int f = 0; f < kFingerCount; ++f) {
    const Finger finger = static_cast<Finger>(f);
    nlohmann::json l = nlohmann::json::array(), g = nlohmann::json::array();
    for (int b = 0; b < bone_count(finger); ++b) {
      l.push_back(a.bone_length[f][b]);
      g.push_back(a.girth[f][b]);
    }
    lengths[std::string(finger_name(finger))] = l;
    girths[std::string(finger_name(finger))] = g;
  }
  return {{"bone_length", lengths}, {"girth", girths}, {"palm_width", a.palm_width},
          {"palm_thickness", a.palm_thickness}};
}

void check_anatomy(const HandAnatomy& a, const std::string& where) {
  for (int f = 0; f < kFingerCount; ++f) {
    const Finger finger = static_cast<Finger>(f);
    for (int b = 0; b < bone_count(finger); ++b) {
      check_factor(a.bone_length[f][b], factor_label(finger, b, "bone_length"), where);
      check_factor(a.girth[f][b], factor_label(finger, b, "girth"), where);
    }
  }
  check_factor(a.palm_width, "palm_width", where);
  check_factor(a.palm_thickness, "palm_thickness", where);
}

}  // namespace hs
