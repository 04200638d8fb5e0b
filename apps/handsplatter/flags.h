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
//   set_options(o, settings);                               // core/settings.h, after the flags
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
// The one PATH of `settings` (PATH=VALUE) that ends in the member an hs::OptionError names
// ("CarveOptions::min_views" -> "carve.min_views"), if exactly one does: a value given by --set
// is then reported under the path the user typed, not under a flag bound to the same member.
std::optional<std::string> setting_of_member(const std::vector<std::string>& settings,
                                             const std::string& member);
}  // namespace hs::cli
