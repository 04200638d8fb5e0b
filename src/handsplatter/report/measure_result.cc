#include "handsplatter/report/measure_result.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "handsplatter/core/error.h"

namespace hs {

const std::vector<ResultPoint>* MeasureResult::default_points() const {
  const auto it = points.find(default_method.substr(0, default_method.rfind('+')));
  return it == points.end() ? nullptr : &it->second;
}

std::optional<std::string> MeasureResult::nothing_measured() const {
  for (const ResultAngle& a : angles) {
    if (a.angle_deg) return std::nullopt;
  }
  if (!capture.problems.empty()) return capture.problems.front();
  if (angles.empty()) return std::string("no joint was measured");
  const bool one_reason = std::all_of(angles.begin(), angles.end(),
                                      [&](const ResultAngle& a) { return a.why == angles.front().why; });
  if (one_reason) return angles.front().why;
  return "every joint failed its checks (the reasons are in angles.csv; the first, " +
         angles.front().finger + " " + angles.front().joint + ": " + angles.front().why + ")";
}

std::string measure_result_text(const MeasureResult& result) {
  return nlohmann::json(result).dump(2) + "\n";
}

MeasureResult parse_measure_result(const std::string& text, const std::string& where) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("result.json is not JSON (") + e.what() + ")", where);
  }
  if (!j.is_object()) throw Error("result.json is not a JSON object", where);
  const auto format = j.find("format");
  if (format == j.end() || !format->is_number_integer() || *format != kMeasureResultFormat) {
    throw Error("result.json is of another HandSplatter version (format " +
                    (format == j.end() ? std::string("none") : format->dump()) + "; this one reads " +
                    std::to_string(kMeasureResultFormat) +
                    "): measure again into the same folder (its finished stages are reused)",
                where);
  }
  try {
    return j.get<MeasureResult>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("malformed result.json (") + e.what() + ")", where);
  }
}

MeasureResult read_measure_result(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error("cannot read result.json", file.string());
  std::ostringstream text;
  text << in.rdbuf();
  return parse_measure_result(text.str(), file.string());
}

}  // namespace hs
