#include "handsplatter/core/settings.h"

#include <algorithm>
#include <cstdint>

namespace hs {
namespace {

using nlohmann::json;

void add_paths(const json& j, const std::string& at, std::string& out) {
  if (j.is_object() && !j.empty()) {
    for (const auto& [k, v] : j.items()) add_paths(v, at.empty() ? k : at + "." + k, out);
  } else if (j.is_array() && !j.empty() && (j[0].is_object() || j[0].is_array())) {
    for (std::size_t i = 0; i < j.size(); ++i) add_paths(j[i], at + "." + std::to_string(i), out);
  } else {
    out += at + " = " + j.dump() + "\n";
  }
}

const char* kind_of(const json& j) {
  if (j.is_boolean()) return "true or false";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "a list";
  if (j.is_object()) return "a group of options";
  return "a value";
}

}  // namespace

std::string list_settings(const json& j) {
  std::string out;
  add_paths(j, "", out);
  return out;
}

json apply_settings(json j, const std::vector<std::string>& settings) {
  for (const std::string& setting : settings) {
    const auto eq = setting.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError("a setting is PATH=VALUE (e.g. train.iterations=3000)", setting);
    }
    const std::string path = setting.substr(0, eq), text = setting.substr(eq + 1);
    std::string pointer;
    for (std::size_t start = 0; start <= path.size();) {
      const auto dot = std::min(path.find('.', start), path.size());
      pointer += "/" + path.substr(start, dot - start);
      start = dot + 1;
    }
    const json::json_pointer at(pointer);
    if (!j.contains(at)) {
      throw UsageError("no option " + path, setting);
    }
    json value = json::parse(text, nullptr, false);
    if (value.is_discarded()) value = text;  // a bare word: a string
    const json& old = j.at(at);
    const bool same_kind = old.is_null() || value.is_null() || old.type() == value.type() ||
                           (old.is_number() && value.is_number());
    if (!same_kind || old.is_object()) {
      throw UsageError("option " + path + " takes " + kind_of(old) + ", not " + text, setting);
    }
    if ((old.is_number_integer() && value.is_number_float()) ||
        (old.is_number_unsigned() && value.is_number_integer() && value.get<std::int64_t>() < 0)) {
      throw UsageError("option " + path + " takes a whole number" +
                           (old.is_number_unsigned() ? " of at least 0" : "") + ", not " + text,
                       setting);
    }
    j.at(at) = value;
  }
  return j;
}

void throw_bad_setting(const std::vector<std::string>& settings, std::string why) {
  if (why.rfind("[json.exception", 0) == 0 && why.find("] ") != std::string::npos) {
    why = why.substr(why.find("] ") + 2);  // nlohmann's own prefix says nothing to a user
  }
  std::string all;
  for (const auto& s : settings) all += (all.empty() ? "" : " ") + s;
  throw UsageError("the settings do not make valid options (" + why + ")", all);
}

}  // namespace hs
