#include "flags.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "handsplatter/core/error.h"

namespace hs::cli {
namespace {

std::map<const void*, std::string>& flags() {
  static std::map<const void*, std::string> bound;
  return bound;
}

}  // namespace

void remember_flag(const void* variable, const std::string& flag) { flags()[variable] = flag; }

std::optional<std::string> flag_of(const void* variable) {
  const auto it = flags().find(variable);
  if (it == flags().end()) return std::nullopt;
  return it->second;
}

}  // namespace hs::cli

namespace hs::cli {
namespace {

using nlohmann::json;

void list_paths(const json& j, const std::string& at, std::string& out) {
  if (j.is_object() && !j.empty()) {
    for (const auto& [k, v] : j.items()) list_paths(v, at.empty() ? k : at + "." + k, out);
  } else if (j.is_array() && !j.empty() && (j[0].is_object() || j[0].is_array())) {
    for (std::size_t i = 0; i < j.size(); ++i) list_paths(j[i], at + "." + std::to_string(i), out);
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

void add_settings(CLI::App& cmd, std::vector<std::string>& settings, std::function<json()> current) {
  cmd.add_option("--set", settings,
                 "Any option by its path, PATH=VALUE, e.g. train.lr_means=2e-4 (repeatable; "
                 "--list-options lists every path with its default); applied after the other flags")
      ->group("All options")
      ->type_name("PATH=VALUE");
  cmd.add_flag_callback(
         "--list-options",
         [current] {
           std::string out;
           list_paths(current(), "", out);
           std::fputs(out.c_str(), stdout);
           throw CLI::Success();
         },
         "Print every option's path and value (with the flags given so far) and exit")
      ->group("All options");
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
      throw UsageError("no option " + path + " (--list-options lists them)", setting);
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

}  // namespace hs::cli
