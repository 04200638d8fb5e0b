// The one place that knows where the set-up put the models and meshes.
//
// Looked up in $HANDSPLATTER_ASSETS when set, else the folder scripts/setup.sh fills
// (<source tree>/assets, fixed at build time). A missing asset, or one whose sha256 is not the
// one scripts/assets.sha256 pins (compiled in), is an hs::Error that names the file and the
// command that fetches it: a model replaced or damaged after the set-up must not measure.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace hs {

std::filesystem::path asset_dir();
// The full path of an existing asset, e.g. asset_path("hand_landmark_full.tflite").
std::filesystem::path asset_path(std::string_view name);
// The file's sha256 as 64 lower-case hex digits.
std::string sha256_hex(const std::filesystem::path& path);
std::string sha256_hex_of_bytes(std::string_view bytes);

}  // namespace hs
