#include "flags.h"

#include <cstdio>
#include <map>

#include "handsplatter/core/settings.h"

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

void add_settings(CLI::App& cmd, std::vector<std::string>& settings, std::function<nlohmann::json()> current) {
  cmd.add_option("--set", settings,
                 "Any option by its path, PATH=VALUE, e.g. train.lr_means=2e-4 (repeatable; "
                 "--list-options lists every path with its default); applied after the other flags")
      ->group("All options")
      ->type_name("PATH=VALUE");
  cmd.add_flag_callback(
         "--list-options",
         [current] {
           std::fputs(list_settings(current()).c_str(), stdout);
           throw CLI::Success();
         },
         "Print every option's path and value (with the flags given so far) and exit")
      ->group("All options");
}

std::optional<std::string> setting_of_member(const std::vector<std::string>& settings,
                                             const std::string& member) {
  const std::size_t colons = member.rfind("::");
  const std::string name = colons == std::string::npos ? member : member.substr(colons + 2);
  std::optional<std::string> found;
  for (const std::string& setting : settings) {
    const std::string path = setting.substr(0, setting.find('='));
    const std::size_t dot = path.rfind('.');
    if ((dot == std::string::npos ? path : path.substr(dot + 1)) != name) continue;
    if (found && *found != path) return std::nullopt;  // two paths end in it: cannot tell
    found = path;
  }
  return found;
}

}  // namespace hs::cli
