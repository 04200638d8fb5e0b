#include "handsplatter/core/assets.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// FIPS 180-2's examples.
TEST(Assets, Sha256OfKnownMessages) {
  const fs::path dir = fs::temp_directory_path() / "hs_assets_test_sha";
  fs::create_directories(dir);
  write(dir / "empty", "");
  write(dir / "abc", "abc");
  EXPECT_EQ(sha256_hex(dir / "empty"), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex(dir / "abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_THROW(sha256_hex(dir / "none"), Error);
  fs::remove_all(dir);
}

// The real asset passes; a copy with one byte changed, a file the pins do not name, and a
// missing file are refused, each naming the file.
TEST(Assets, AReplacedOrDamagedAssetIsRefused) {
  const fs::path real = asset_path("left.glb");
  const fs::path good = fs::temp_directory_path() / "hs_assets_test_good";
  const fs::path bad = fs::temp_directory_path() / "hs_assets_test_bad";
  for (const auto& d : {good, bad}) {
    fs::remove_all(d);
    fs::create_directories(d);
    fs::copy_file(real, d / "left.glb");
  }
  {
    std::fstream f(bad / "left.glb", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(1000);
    f.put('\x5a');
  }
  write(bad / "extra.bin", "x");
  const std::string before = asset_dir().string();
  ::setenv("HANDSPLATTER_ASSETS", good.c_str(), 1);
  EXPECT_EQ(asset_path("left.glb"), good / "left.glb");
  ::setenv("HANDSPLATTER_ASSETS", bad.c_str(), 1);
  try {
    asset_path("left.glb");
    FAIL() << "a damaged asset was accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("is not the pinned version"), std::string::npos) << e.what();
    EXPECT_EQ(e.where(), (bad / "left.glb").string());
  }
  EXPECT_THROW(asset_path("extra.bin"), Error);
  try {
    asset_path("right.glb");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("missing asset right.glb"), std::string::npos) << e.what();
  }
  ::setenv("HANDSPLATTER_ASSETS", before.c_str(), 1);
  fs::remove_all(good);
  fs::remove_all(bad);
}

}  // namespace
}  // namespace hs
