// Options bound to variables, remembered by address, so that an hs::OptionError thrown by a
// library's check() on a bound member can be reported under the flag the user typed (the
// libraries name the setting and its struct member, never a flag).
//
//   add_bound(cmd, "--carve-fraction", o.carve.min_inside_fraction, "...")->group(carve);
//
// And every option of a described struct (core/describe.h) by its path in the struct's JSON
// form, derived from the description so that a new member needs no line here:
//
//   add_settings(cmd, settings, [&] { return json(o); });  // --set PATH=VALUE, --list-options
//   set_options(o, settings);                               // after the flags: --set wins
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace hs::cli {

void remember_flag(const void* variable, const std::string& flag);
std::optional<std::string> flag_of(const void* variable);  // the flag bound to it, if any

template <typename T>
CLI::Option* add_bound(CLI::App& cmd, const std::string& name, T& variable,
                       const std::string& description = "") {
  CLI::Option* option = cmd.add_option(name, variable, description);
  remember_flag(&variable, option->get_name());
  return option;
}

// --set PATH=VALUE (repeatable) into `settings`, and --list-options, which prints every path
// of `current()` with its value and exits.
void add_settings(CLI::App& cmd, std::vector<std::string>& settings,
                  std::function<nlohmann::json()> current);
// `j` with each PATH=VALUE applied: PATH is dotted (train.lr_means, colmap.retries.0.min_inliers),
// VALUE JSON where it parses as JSON, else a string. hs::UsageError for a path that is not an
// option or a value of another kind than the option's.
nlohmann::json apply_settings(nlohmann::json j, const std::vector<std::string>& settings);
// A hs::UsageError for settings that parse but do not make a valid options struct.
[[noreturn]] void throw_bad_setting(const std::vector<std::string>& settings, std::string why);

template <typename Options>
void set_options(Options& options, const std::vector<std::string>& settings) {
  if (settings.empty()) return;
  const nlohmann::json j = apply_settings(nlohmann::json(options), settings);
  try {
    options = j.get<Options>();
  } catch (const nlohmann::json::exception& e) {
    throw_bad_setting(settings, e.what());
  }
  // A value that became another on the way in (out of its type's range).
  const nlohmann::json back(options);
  if (back != j) {
    throw_bad_setting(settings, "out of range: " + nlohmann::json::diff(j, back)[0]["path"].get<std::string>());
  }
}

}  // namespace hs::cli
