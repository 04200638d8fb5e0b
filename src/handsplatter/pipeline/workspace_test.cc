#include "handsplatter/pipeline/workspace.h"

#include <gtest/gtest.h>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"

namespace hs {
namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("hs_workspace_test_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(Workspace, KeysChangeWithParametersAndUpstream) {
  const std::string a = stage_key("refine", {{"radius", 0.015}, {"it", 20}}, {"k1"});
  EXPECT_EQ(a, stage_key("refine", {{"it", 20}, {"radius", 0.015}}, {"k1"}));  // key order
  EXPECT_NE(a, stage_key("refine", {{"radius", 0.02}, {"it", 20}}, {"k1"}));
  EXPECT_NE(a, stage_key("refine", {{"radius", 0.015}, {"it", 20}}, {"k2"}));
  EXPECT_NE(a, stage_key("angles", {{"radius", 0.015}, {"it", 20}}, {"k1"}));
  EXPECT_EQ(a.size(), 32u);
}

TEST(Workspace, StageIsCurrentOnlyAfterCommitWithTheSameKey) {
  const auto root = fresh_dir("commit");
  Workspace ws(root);
  EXPECT_FALSE(ws.is_current("masks", "k"));
  auto dir = ws.begin("masks");
  write_text_atomic(dir / "a.txt", "1");
  EXPECT_FALSE(ws.is_current("masks", "k"));  // partial work is not a stage
  EXPECT_FALSE(std::filesystem::exists(ws.stage_dir("masks")));
  ws.commit("masks", "k", {{"views", 3}});
  EXPECT_TRUE(ws.is_current("masks", "k"));
  EXPECT_FALSE(ws.is_current("masks", "other"));
  EXPECT_EQ(ws.summary("masks")["views"], 3);
  EXPECT_EQ(read_file(ws.stage_dir("masks") / "a.txt"), "1");

  // Re-running replaces the whole folder: no file of the old run survives.
  dir = ws.begin("masks");
  write_text_atomic(dir / "b.txt", "2");
  ws.commit("masks", "k2");
  EXPECT_FALSE(std::filesystem::exists(ws.stage_dir("masks") / "a.txt"));
  EXPECT_TRUE(ws.is_current("masks", "k2"));
  std::filesystem::remove_all(root);
}

TEST(Workspace, DigestFollowsContent) {
  const auto root = fresh_dir("digest");
  std::filesystem::create_directories(root);
  write_text_atomic(root / "x.jpg", "abc");
  const std::string before = files_digest({root / "x.jpg"});
  write_text_atomic(root / "x.jpg", "abd");
  EXPECT_NE(before, files_digest({root / "x.jpg"}));
  EXPECT_THROW(files_digest({root / "missing.jpg"}), Error);
  write_text_atomic(root / "file", "");
  EXPECT_THROW(Workspace(root / "file"), Error);
}

TEST(Workspace, ASecondRunOnTheSameFolderIsRefusedUntilTheFirstEnds) {
  const auto root = fresh_dir("lock");
  {
    Workspace first(root);
    try {
      Workspace second(root);
      FAIL() << "two workspaces on one folder";
    } catch (const Error& e) {
      EXPECT_NE(e.what_part().find("another run is using this output folder"), std::string::npos);
      EXPECT_EQ(e.where(), root.string());
    }
    Workspace elsewhere(fresh_dir("lock_other"));  // other folders are not affected
  }
  Workspace again(root);  // released with the first
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace hs
