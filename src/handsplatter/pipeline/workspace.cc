#include "handsplatter/pipeline/workspace.h"

#include <array>
#include <cstdint>
#include <fstream>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"

namespace hs {

namespace {

constexpr const char* kStamp = ".stage.json";

// FNV-1a, 64 bits, twice with different offsets for 128 bits: stage keys detect change, they are
// not a security boundary.
struct Digest {
  std::uint64_t a = 0xcbf29ce484222325ull;
  std::uint64_t b = 0x84222325cbf29ce4ull;
  void add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      a = (a ^ bytes[i]) * 0x100000001b3ull;
      b = (b ^ bytes[i]) * 0x100000001b3ull + 1;
    }
  }
  void add(const std::string& s) {
    const std::uint64_t n = s.size();
    add(&n, sizeof n);
    add(s.data(), s.size());
  }
  std::string hex() const {
    static const char* digits = "0123456789abcdef";
    std::string out;
    for (std::uint64_t v : {a, b}) {
      for (int shift = 60; shift >= 0; shift -= 4) out += digits[(v >> shift) & 0xf];
    }
    return out;
  }
};

}  // namespace

std::string stage_key(const std::string& stage, const nlohmann::json& parameters,
                      const std::vector<std::string>& upstream_keys) {
  Digest d;
  d.add(stage);
  d.add(parameters.dump());  // nlohmann::json sorts object keys: the dump is canonical
  for (const auto& key : upstream_keys) d.add(key);
  return d.hex();
}

std::string bytes_digest(const void* data, std::size_t size) {
  Digest d;
  d.add(data, size);
  return d.hex();
}

std::string files_digest(const std::vector<std::filesystem::path>& files) {
  Digest d;
  std::array<char, 1 << 16> buffer{};
  for (const auto& file : files) {
    d.add(file.filename().string());
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error("cannot read file", file.string());
    while (in) {
      in.read(buffer.data(), buffer.size());
      d.add(buffer.data(), static_cast<std::size_t>(in.gcount()));
    }
  }
  return d.hex();
}

Workspace::Workspace(std::filesystem::path root) : root_(std::move(root)) {
  std::error_code ec;
  if (std::filesystem::exists(root_, ec) && !std::filesystem::is_directory(root_, ec)) {
    throw Error("the output path exists and is not a folder", root_.string());
  }
  std::filesystem::create_directories(root_, ec);
  if (ec) throw Error("cannot create the output folder (" + ec.message() + ")", root_.string());
  lock_ = std::make_unique<FileLock>(
      root_ / ".lock",
      "another run is using this output folder; wait for it to finish or choose another folder");
}

Workspace::~Workspace() = default;

bool Workspace::is_current(const std::string& stage, const std::string& key) const {
  const auto stamp = stage_dir(stage) / kStamp;
  std::ifstream in(stamp);
  if (!in) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    return j.value("key", "") == key;
  } catch (const nlohmann::json::exception&) {
    return false;  // a damaged stamp only means the stage runs again
  }
}

std::filesystem::path Workspace::begin(const std::string& stage) {
  const auto partial = root_ / ("." + stage + ".partial");
  std::error_code ec;
  std::filesystem::remove_all(partial, ec);
  std::filesystem::create_directories(partial, ec);
  if (ec) throw Error("cannot create a stage folder (" + ec.message() + ")", partial.string());
  return partial;
}

void Workspace::commit(const std::string& stage, const std::string& key,
                       const nlohmann::json& summary) {
  const auto partial = root_ / ("." + stage + ".partial");
  const auto final_dir = stage_dir(stage);
  nlohmann::json stamp = {{"stage", stage}, {"key", key}, {"summary", summary}};
  write_text_atomic(partial / kStamp, stamp.dump(2) + "\n");
  std::error_code ec;
  // The old stage goes first, aside, so a crash between the two renames leaves no mixed folder.
  const auto old = root_ / ("." + stage + ".old");
  std::filesystem::remove_all(old, ec);
  if (std::filesystem::exists(final_dir)) std::filesystem::rename(final_dir, old, ec);
  if (ec) throw Error("cannot replace stage folder (" + ec.message() + ")", final_dir.string());
  std::filesystem::rename(partial, final_dir, ec);
  if (ec) throw Error("cannot finish stage folder (" + ec.message() + ")", final_dir.string());
  std::filesystem::remove_all(old, ec);
}

nlohmann::json Workspace::summary(const std::string& stage) const {
  const auto stamp = stage_dir(stage) / kStamp;
  std::ifstream in(stamp);
  if (!in) throw Error("stage has not run", stamp.string());
  try {
    return nlohmann::json::parse(in).value("summary", nlohmann::json::object());
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("damaged stage stamp (") + e.what() + ")", stamp.string());
  }
}

}  // namespace hs
