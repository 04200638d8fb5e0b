#include "handsplatter/study/study.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/image.h"
#include "handsplatter/goniometry/hand_model.h"
#include "handsplatter/stats/csv.h"
#include "handsplatter/video/video_file.h"

namespace hs::study {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool hidden(const fs::path& p) { return p.filename().string().rfind('.', 0) == 0; }

// Why a subject name cannot be one, or empty when it can.
std::string subject_problem(const std::string& subject) {
  if (subject.empty()) return "an empty subject name";
  if (subject[0] == '.') return "subject '" + subject + "' starts with '.'";
  for (char c : subject) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') {
      return "subject '" + subject + "' has a character other than letters, digits, '.', '_', '-'";
    }
  }
  return "";
}

std::vector<fs::path> sorted_entries(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!hidden(it->path())) out.push_back(it->path());
  }
  if (ec) throw Error("cannot list the folder (" + ec.message() + ")", dir.string());
  std::sort(out.begin(), out.end());
  return out;
}

// The photos of one SUBJECT/HAND folder: its photos/ subfolder, else its own photos, else its
// one video.
fs::path hand_input(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_directory(dir / "photos", ec)) return dir / "photos";
  std::size_t images = 0;
  std::vector<fs::path> videos;
  for (const fs::path& p : sorted_entries(dir)) {
    if (!fs::is_regular_file(p, ec)) continue;
    if (has_image_extension(p)) ++images;
    if (has_video_extension(p)) videos.push_back(p);
  }
  if (images > 0) return dir;
  if (videos.size() == 1) return videos[0];
  if (videos.size() > 1) {
    throw Error("more than one video: keep one per hand, or give a manifest", dir.string());
  }
  throw Error("no photos: expected a photos/ folder, photos, or one video", dir.string());
}

void check_unique(const std::vector<StudyHand>& hands, const std::string& where) {
  std::map<std::pair<std::string, std::string>, int> seen;
  for (const StudyHand& h : hands) {
    if (++seen[{h.subject, h.hand}] > 1) {
      throw Error("subject " + h.subject + " has more than one " + h.hand + " hand", where);
    }
  }
}

// A described struct from its JSON file; `what` names it in errors.
template <typename T>
T read_json(const fs::path& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open " + what, path.string());
  try {
    return nlohmann::json::parse(in).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw Error("not " + what + " (" + e.what() + ")", path.string());
  }
}

void sort_hands(std::vector<StudyHand>& hands) {
  std::sort(hands.begin(), hands.end(), [](const StudyHand& a, const StudyHand& b) {
    return std::tie(a.subject, a.hand) < std::tie(b.subject, b.hand);
  });
}

std::vector<StudyHand> discover_folder(const fs::path& study) {
  std::vector<StudyHand> hands;
  std::error_code ec;
  for (const fs::path& subject_dir : sorted_entries(study)) {
    if (!fs::is_directory(subject_dir, ec)) continue;
    const std::string subject = subject_dir.filename().string();
    if (const std::string problem = subject_problem(subject); !problem.empty()) {
      throw Error(problem, subject_dir.string());
    }
    bool any = false;
    for (const fs::path& hand_dir : sorted_entries(subject_dir)) {
      if (!fs::is_directory(hand_dir, ec)) continue;
      const std::string hand = lower(hand_dir.filename().string());
      if (!handedness_from_name(hand)) {
        throw Error("a hand's folder must be called left or right", hand_dir.string());
      }
      hands.push_back({subject, hand, fs::absolute(hand_input(hand_dir)).lexically_normal()});
      any = true;
    }
    if (!any) throw Error("no left/ or right/ folder in this subject", subject_dir.string());
  }
  if (hands.empty()) {
    throw Error("no subjects: expected SUBJECT/HAND/photos folders or a CSV manifest",
                study.string());
  }
  check_unique(hands, study.string());  // left/ and Left/
  sort_hands(hands);
  return hands;
}

}  // namespace

std::vector<StudyHand> read_manifest(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open the manifest", path.string());
  stats::CsvReader csv(in, path.string());
  stats::CsvRecord record;
  if (!csv.next(record)) throw Error("the manifest is empty", path.string());
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < record.fields.size(); ++i) column[lower(record.fields[i])] = i;
  for (const char* name : {"subject", "hand", "photos"}) {
    if (!column.count(name)) {
      throw Error(std::string("missing column '") + name + "' (need subject,hand,photos)",
                  at_line(path, 1));
    }
  }
  const fs::path base = fs::absolute(path).parent_path();
  std::vector<StudyHand> hands;
  while (csv.next(record)) {
    const std::string where = at_line(path, record.line);
    auto field = [&](const char* name) {
      const std::size_t i = column[name];
      if (i >= record.fields.size()) throw Error(std::string("no ") + name + " field", where);
      return record.fields[i];
    };
    StudyHand h{field("subject"), lower(field("hand")), field("photos")};
    if (const std::string problem = subject_problem(h.subject); !problem.empty()) {
      throw Error(problem, where);
    }
    if (!handedness_from_name(h.hand)) {
      throw Error("hand '" + h.hand + "' is not left or right", where);
    }
    if (h.input.empty()) throw Error("an empty photos field", where);
    if (h.input.is_relative()) h.input = base / h.input;
    h.input = h.input.lexically_normal();
    std::error_code ec;
    if (!fs::is_directory(h.input, ec) && !fs::is_regular_file(h.input, ec)) {
      throw Error("photos " + h.input.string() + " is neither a folder nor a video", where);
    }
    hands.push_back(std::move(h));
  }
  if (hands.empty()) throw Error("the manifest lists no hands", path.string());
  check_unique(hands, path.string());
  sort_hands(hands);
  return hands;
}

std::vector<StudyHand> discover_study(const fs::path& study) {
  std::error_code ec;
  if (fs::is_directory(study, ec)) return discover_folder(study);
  if (fs::is_regular_file(study, ec)) return read_manifest(study);
  throw Error("no such study folder or manifest", study.string());
}

std::string manifest_csv(const std::vector<StudyHand>& hands) {
  std::string text = "subject,hand,photos\n";
  for (const StudyHand& h : hands) {
    text += h.subject + "," + h.hand + "," + stats::csv_field(h.input.string()) + "\n";
  }
  return text;
}

void check_output_folder(const fs::path& out, const fs::path& study,
                         const std::vector<StudyHand>& hands) {
  std::error_code ec;
  if (fs::is_directory(study, ec) && is_within(out, study)) {
    throw UsageError("the output folder is inside the study folder (nothing is written there)",
                     out.string());
  }
  for (const StudyHand& h : hands) {
    if (is_within(out, h.input)) {
      throw UsageError("the output folder is inside the photos of " + h.subject + " " + h.hand,
                       out.string());
    }
  }
}

fs::path hand_workspace(const StudyHand& hand) { return fs::path("hands") / hand.subject / hand.hand; }

HandOutcome read_outcome(const fs::path& path) { return read_json<HandOutcome>(path, "a hand's outcome"); }

WorkflowConfig read_workflow_config(const fs::path& path) {
  return read_json<WorkflowConfig>(path, "the workflow's config");
}

}  // namespace hs::study
