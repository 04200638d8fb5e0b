#include "handsplatter/study/study.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"

namespace hs::study {
namespace {

namespace fs = std::filesystem;

class StudyLayout : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("hs_study_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  void touch(const fs::path& relative) {
    fs::create_directories((root_ / relative).parent_path());
    std::ofstream(root_ / relative) << "x";
  }
  std::string error_of(const fs::path& study) {
    try {
      discover_study(study);
    } catch (const Error& e) {
      return e.what_part() + " @ " + e.where();
    }
    return "";
  }
  fs::path root_;
};

TEST_F(StudyLayout, FindsEveryLayoutOfAFolder) {
  touch("P02/right/photos/a.jpg");
  touch("P01/Left/img_1.JPG");
  touch("P01/right/sweep.mp4");
  touch(".cache/left/photos/a.jpg");  // hidden: skipped
  const std::vector<StudyHand> hands = discover_study(root_);
  ASSERT_EQ(hands.size(), 3u);
  EXPECT_EQ(hands[0].subject, "P01");
  EXPECT_EQ(hands[0].hand, "left");
  EXPECT_EQ(hands[0].input, root_ / "P01/Left");
  EXPECT_EQ(hands[1].input, root_ / "P01/right/sweep.mp4");
  EXPECT_EQ(hands[2].input, root_ / "P02/right/photos");
  EXPECT_EQ(hand_workspace(hands[2]), fs::path("hands/P02/right"));
}

TEST_F(StudyLayout, ManifestRoundTripsWithAbsolutePaths) {
  touch("data/s1/a.jpg");
  touch("data/clip, one.mp4");
  std::ofstream(root_ / "m.csv") << "Subject,hand,photos,notes\n"
                                    "s2,RIGHT,\"data/clip, one.mp4\",x\n"
                                    "s1,left,data/s1,\n";
  const std::vector<StudyHand> hands = discover_study(root_ / "m.csv");
  ASSERT_EQ(hands.size(), 2u);
  EXPECT_EQ(hands[0].subject, "s1");
  EXPECT_EQ(hands[1].hand, "right");
  EXPECT_EQ(hands[1].input, root_ / "data/clip, one.mp4");
  fs::create_directories(root_ / "out");
  write_text_atomic(root_ / "out/manifest.csv", manifest_csv(hands));
  const std::vector<StudyHand> again = read_manifest(root_ / "out/manifest.csv");
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again[1].input, hands[1].input);
  EXPECT_EQ(again[0].subject, "s1");
}

TEST_F(StudyLayout, EveryProblemNamesWhere) {
  EXPECT_NE(error_of(root_ / "missing").find("no such study folder or manifest"),
            std::string::npos);
  EXPECT_NE(error_of(root_).find("no subjects"), std::string::npos);
  touch("P1/middle/a.jpg");
  EXPECT_NE(error_of(root_).find("must be called left or right @ " + (root_ / "P1/middle").string()),
            std::string::npos);
  fs::remove_all(root_ / "P1");
  touch("P1/left/notes.txt");
  EXPECT_NE(error_of(root_).find("no photos"), std::string::npos);
  fs::remove_all(root_ / "P1");
  touch("P 1/left/a.jpg");
  EXPECT_NE(error_of(root_).find("character other than"), std::string::npos);
  fs::remove_all(root_ / "P 1");
  touch("P1/left/a.mp4");
  touch("P1/left/b.mp4");
  EXPECT_NE(error_of(root_).find("more than one video"), std::string::npos);
  fs::remove_all(root_ / "P1");

  touch("a/x.jpg");
  const auto manifest = [&](const std::string& text) {
    std::ofstream(root_ / "m.csv") << text;
    return error_of(root_ / "m.csv");
  };
  EXPECT_NE(manifest("subject,photos\ns1,a\n").find("missing column 'hand'"), std::string::npos);
  EXPECT_NE(manifest("subject,hand,photos\ns1,both,a\n").find("not left or right @ " +
                                                              (root_ / "m.csv").string() +
                                                              " line 2"),
            std::string::npos);
  EXPECT_NE(manifest("subject,hand,photos\ns1,left,nowhere\n").find("neither a folder"),
            std::string::npos);
  EXPECT_NE(manifest("subject,hand,photos\ns1,left,a\ns1,LEFT,a\n").find("more than one left"),
            std::string::npos);
  EXPECT_NE(manifest("subject,hand,photos\n").find("lists no hands"), std::string::npos);
  EXPECT_NE(manifest("subject,hand,photos\ns1,left\n").find("no photos field"),
            std::string::npos);
  EXPECT_NE(manifest("subject,hand,photos\n\"s1,left,a\n").find("line 2"), std::string::npos);
}

TEST_F(StudyLayout, OutcomesRoundTripAndRefuseOtherFiles) {
  const HandOutcome failed{"failed", 1, "COLMAP registered 3 of 24 views", 12.5};
  write_text_atomic(root_ / "o.json", nlohmann::json(failed).dump());
  const HandOutcome back = read_outcome(root_ / "o.json");
  EXPECT_EQ(back.status, "failed");
  EXPECT_EQ(back.exit_code, 1);
  EXPECT_EQ(back.error, failed.error);
  write_text_atomic(root_ / "bad.json", "{\"status\": \"measured\"}");
  EXPECT_THROW(read_outcome(root_ / "bad.json"), Error);
  EXPECT_THROW(read_outcome(root_ / "none.json"), Error);
}

}  // namespace
}  // namespace hs::study
