// Options bound to variables, remembered by address, so that an hs::OptionError thrown by a
// library's check() on a bound member can be reported under the flag the user typed (the
// libraries name the setting and its struct member, never a flag).
//
//   add_bound(cmd, "--carve-fraction", o.carve.min_inside_fraction, "...")->group(carve);
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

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

}  // namespace hs::cli
