#include "handsplatter/core/assets.h"

#include <openssl/evp.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>

#include "asset_pins.h"
#include "handsplatter/core/error.h"

namespace hs {
namespace {

std::string_view pinned_sha256(std::string_view name) {
  for (const auto& [pinned, sha] : detail::kAssetPins) {
    if (pinned == name) return sha;
  }
  return {};
}

}  // namespace

std::filesystem::path asset_dir() {
  if (const char* env = std::getenv("HANDSPLATTER_ASSETS"); env != nullptr && *env != '\0') {
    return env;
  }
  return HS_DEFAULT_ASSET_DIR;
}

std::string sha256_hex_of_bytes(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1) {
    throw Error("OpenSSL could not compute a sha256", "sha256");
  }
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 15];
  }
  return hex;
}

std::string sha256_hex(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read the file", path.string());
  const std::string bytes(std::istreambuf_iterator<char>(in), {});
  if (in.bad()) throw Error("cannot read the file", path.string());
  return sha256_hex_of_bytes(bytes);
}

std::filesystem::path asset_path(std::string_view name) {
  const std::filesystem::path path = asset_dir() / name;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw Error("missing asset " + std::string(name) +
                    " (run `bash scripts/setup.sh`, or point HANDSPLATTER_ASSETS at a folder "
                    "that holds it)",
                path.string());
  }
  const std::string_view want = pinned_sha256(name);
  if (want.empty()) {
    throw Error("asset " + std::string(name) + " has no pinned sha256 in scripts/assets.sha256",
                path.string());
  }
  // Checked once per file version a process sees: models are loaded many times over.
  static std::mutex mutex;
  static std::map<std::filesystem::path, std::filesystem::file_time_type> verified;
  const auto stamp = std::filesystem::last_write_time(path, ec);
  std::lock_guard lock(mutex);
  if (const auto it = verified.find(path); !ec && it != verified.end() && it->second == stamp) {
    return path;
  }
  if (sha256_hex(path) != want) {
    throw Error("asset " + std::string(name) +
                    " is not the pinned version (its sha256 differs from scripts/assets.sha256: "
                    "damaged or replaced); run `bash scripts/setup.sh` to fetch it again",
                path.string());
  }
  if (!ec) verified[path] = stamp;
  return path;
}

}  // namespace hs
