#include "flags.h"

#include <map>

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
