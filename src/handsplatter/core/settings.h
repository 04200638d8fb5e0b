// Any member of a described struct (core/describe.h) set by its path in the struct's JSON
// form, from "PATH=VALUE" text: the one way a front end (the CLI's --set, the bench tools)
// reaches every option without a line per option.
//
//   set_options(options, {"train.lr_means=2e-4", "colmap.retries.0.min_inliers=12"});
//
// PATH is dotted, list elements by index; VALUE is JSON where it parses as JSON, else a string.
// A path that is not an option, a value of another kind than the option's (a word for a
// number, 2.5 for a whole number, a name the enum lacks) or one that does not survive the
// round trip (out of its type's range) is an hs::UsageError naming the setting.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "handsplatter/core/error.h"

namespace hs {

// `j` with each PATH=VALUE applied.
nlohmann::json apply_settings(nlohmann::json j, const std::vector<std::string>& settings);
// A hs::UsageError for settings that parse but do not make a valid options struct.
[[noreturn]] void throw_bad_setting(const std::vector<std::string>& settings, std::string why);

template <typename Options>
void set_options(Options& options, const std::vector<std::string>& settings) {
  if (settings.empty()) return;
  const nlohmann::json j = apply_settings(nlohmann::json(options), settings);
  Options parsed;
  try {
    parsed = j.get<Options>();
  } catch (const nlohmann::json::exception& e) {
    throw_bad_setting(settings, e.what());
  }
  // A value that became another on the way in (out of its type's range).
  const nlohmann::json back(parsed);
  if (back != j) {
    throw_bad_setting(settings, "out of range: " + nlohmann::json::diff(j, back)[0]["path"].get<std::string>());
  }
  options = std::move(parsed);  // only whole: a refused setting changes nothing
}

// Every leaf path of `j` with its value, one "path = value" line each.
std::string list_settings(const nlohmann::json& j);

}  // namespace hs
