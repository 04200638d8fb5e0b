#include "handsplatter/core/file_util.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

TEST(FileUtil, FailedWriterLeavesNoFile) {
  const auto dir = std::filesystem::temp_directory_path() / "hs_file_util_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  EXPECT_THROW(write_file_atomic(dir / "out.txt",
                                 [](std::ostream& out) {
                                   out << "half";
                                   throw std::runtime_error("crash mid-write");
                                 }),
               std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_empty(dir));  // neither out.txt nor a temporary is left

  write_text_atomic(dir / "out.txt", "whole");
  EXPECT_EQ(read_file(dir / "out.txt"), "whole");
  std::filesystem::remove_all(dir);
}

// Whole path components, after resolving: a sibling that shares a name's prefix is outside, a
// path that climbs out with ".." is outside, one that climbs back in is inside.
TEST(FileUtil, IsWithinComparesResolvedComponents) {
  const auto root = std::filesystem::temp_directory_path() / "hs_file_util_within";
  std::filesystem::create_directories(root / "photos");
  EXPECT_TRUE(is_within(root / "photos", root / "photos"));
  EXPECT_TRUE(is_within(root / "photos" / "out" / "x", root / "photos"));
  EXPECT_FALSE(is_within(root / "photos_extra", root / "photos"));
  EXPECT_FALSE(is_within(root / "photos" / ".." / "out", root / "photos"));
  EXPECT_TRUE(is_within(root / "elsewhere" / ".." / "photos" / "out", root / "photos"));
  EXPECT_FALSE(is_within(root, root / "photos"));
  std::filesystem::remove_all(root);
}

TEST(FileUtil, ReadMissingFileNamesIt) {
  try {
    read_file("/nonexistent/x.bin");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "/nonexistent/x.bin");
  }
}

}  // namespace
}  // namespace hs
