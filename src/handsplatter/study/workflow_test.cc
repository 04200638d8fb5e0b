// The study workflow end to end with the real snakemake and the real binary: a 4-hand study
// (three copies of the shared test capture and one hand with a single photo) measured, run
// again (nothing to do), then one workspace deleted and a subject added, that run killed half
// way and run again (only those two re-measured, resuming their finished stages; the cohort
// outputs remade). Skipped where snakemake is not installed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <thread>

#include "handsplatter/core/file_util.h"
#include "handsplatter/core/subprocess.h"
#include "handsplatter/stats/angle_table.h"
#include "handsplatter/study/study.h"
#include "handsplatter/synth/test_capture.h"

extern char** environ;

namespace hs::study {
namespace {

namespace fs = std::filesystem;

class StudyWorkflow : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!find_executable("snakemake")) GTEST_SKIP() << "snakemake is not installed";
    root_ = fs::temp_directory_path() / ("hs_workflow_" + std::to_string(getpid()));
    fs::remove_all(root_);
    images_ = testing::shared_test_capture() / "images";
    for (const char* s : {"P1", "P2", "P3"}) add_subject(s);
    fs::create_directories(root_ / "study/P5/left/photos");
    fs::copy_file(*fs::directory_iterator(images_), root_ / "study/P5/left/photos/only.jpg");
    // The capture's truth, once per subject.
    const stats::AngleTable truth =
        stats::read_angle_table(testing::shared_test_capture() / "truth/angles.csv");
    std::ofstream ref(root_ / "ref.csv");
    ref << "subject,hand,finger,joint,angle_deg\n";
    for (const char* s : {"P1", "P2", "P3", "P4"}) {
      for (const stats::AngleRow& r : truth.rows) {
        ref << s << ",left," << r.key.finger << "," << r.key.joint << "," << *r.angle_deg << "\n";
      }
    }
  }
  void TearDown() override {
    if (!root_.empty()) fs::remove_all(root_);
  }
  void add_subject(const std::string& s) {
    fs::create_directories(root_ / "study" / s / "left");
    fs::create_directory_symlink(images_, root_ / "study" / s / "left/photos");
  }
  // `handsplatter study` with the test's small settings; its output in `log`.
  int study(const std::string& log, std::vector<std::string> extra = {}) {
    return run_process(argv_of(std::move(extra)), root_ / log).exit_code;
  }
  std::vector<std::string> argv_of(std::vector<std::string> extra) {
    std::vector<std::string> argv = {std::string(HS_TEST_BINARY_DIR) + "/handsplatter",
                                     "study",
                                     (root_ / "study").string(),
                                     "--out",
                                     (root_ / "out").string(),
                                     "--cores",
                                     "2",
                                     "--measure",
                                     "--iterations 100 --train-size 320 --max-size 640"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  }
  // The study in a process group of its own, so that the test can kill all of it.
  static pid_t start_study(const std::vector<std::string>& argv, const fs::path& log) {
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
    std::vector<std::string> args = argv;
    std::vector<char*> c_args;
    for (std::string& a : args) c_args.push_back(a.data());
    c_args.push_back(nullptr);
    pid_t pid = -1;
    const int spawned = posix_spawn(&pid, c_args[0], &files, &attr, c_args.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attr);
    return spawned == 0 ? pid : -1;
  }
  // Every reading compared, wide ones too: these small captures' intervals are wide, and the
  // agreement and its plots are what the test looks at.
  std::vector<std::string> reference() {
    return {"--reference", (root_ / "ref.csv").string(), "--include", "ok,wide"};
  }
  std::map<std::string, fs::file_time_type> outcome_times() {
    std::map<std::string, fs::file_time_type> t;
    for (const char* s : {"P1", "P2", "P3", "P4"}) {
      const fs::path p = root_ / "out/hands" / s / "left/outcome.json";
      if (fs::exists(p)) t[s] = fs::last_write_time(p);
    }
    return t;
  }
  std::string text(const std::string& relative) { return read_file(root_ / relative); }
  fs::path root_;
  fs::path images_;
};

TEST_F(StudyWorkflow, RunsResumesAndRedoesOnlyWhatChanged) {
  // A dry run under the SLURM profile lists every job with its resources and runs nothing.
  ASSERT_EQ(study("dry.log", {"--profile", std::string(HS_TEST_SOURCE_DIR) +
                                               "/workflow/profiles/slurm",
                              "--dry-run"}),
            0)
      << text("dry.log");
  const std::string dry = text("dry.log");
  EXPECT_NE(dry.find("measure        4              4              4"), std::string::npos) << dry;
  EXPECT_NE(dry.find("mem_mb=2000"), std::string::npos);
  EXPECT_NE(dry.find("runtime=30"), std::string::npos);
  EXPECT_NE(dry.find("slurm_partition=main"), std::string::npos);
  EXPECT_FALSE(fs::exists(root_ / "out/hands"));

  ASSERT_EQ(study("run1.log", reference()), 0) << text("run1.log");
  EXPECT_EQ(read_outcome(root_ / "out/hands/P1/left/outcome.json").status, "measured");
  const HandOutcome failed = read_outcome(root_ / "out/hands/P5/left/outcome.json");
  EXPECT_EQ(failed.status, "failed");
  EXPECT_EQ(failed.exit_code, 1);
  EXPECT_NE(failed.error.find("at least 2 images"), std::string::npos) << failed.error;
  const stats::AngleTable cohort = stats::read_angle_table(root_ / "out/cohort/angles.csv");
  std::map<std::string, int> rows;
  for (const stats::AngleRow& r : cohort.rows) ++rows[r.key.subject];
  EXPECT_EQ(rows.size(), 3u);
  EXPECT_GT(rows["P1"], 10);
  EXPECT_TRUE(fs::is_regular_file(root_ / "out/agreement/agreement.json"));
  EXPECT_TRUE(fs::is_regular_file(root_ / "out/agreement/plots/bland_altman_all.svg"));
  EXPECT_NE(text("out/sweep/table1.csv").find("control,no adj.,"), std::string::npos);
  const std::string page = text("out/study.html");
  EXPECT_NE(page.find("4 hands; 3 measured"), std::string::npos);
  EXPECT_NE(page.find("COLMAP needs at least 2 images"), std::string::npos);
  EXPECT_NE(page.find("href=\"hands/P2/left/report.html\""), std::string::npos);
  EXPECT_NE(page.find("estimator <b>ba2007</b>"), std::string::npos);
  EXPECT_NE(page.find("Do the intervals hold the reference?"), std::string::npos);
  EXPECT_NE(page.find("reliability diagram"), std::string::npos);
  EXPECT_NE(text("run1.log").find("3 of 4 hands measured"), std::string::npos);
  EXPECT_FALSE(fs::exists(root_ / "study/P1/left/hands"));  // nothing written into the study

  // Both pages in a real browser, where there is one: no console errors, the hand's 3-D view
  // draws and turns when dragged. Screenshots in the build tree, to look at.
  if (find_executable("chromium") && find_executable("node")) {
    const std::string check = std::string(HS_TEST_SOURCE_DIR) + "/scripts/browser_check.js";
    const std::string shots = std::string(HS_TEST_BINARY_DIR) + "/screenshots";
    EXPECT_EQ(run_process({"node", check, (root_ / "out/study.html").string(), shots, "study"},
                          root_ / "browser.log")
                  .exit_code,
              0)
        << text("browser.log");
    EXPECT_EQ(run_process({"node", check, (root_ / "out/hands/P1/left/report.html").string(),
                           shots, "report", "--expect-3d"},
                          root_ / "browser.log")
                  .exit_code,
              0)
        << text("browser.log");
  }

  const auto first = outcome_times();
  const auto page_time = fs::last_write_time(root_ / "out/study.html");
  ASSERT_EQ(study("run2.log", reference()), 0) << text("run2.log");
  EXPECT_NE(text("run2.log").find("Nothing to be done"), std::string::npos) << text("run2.log");
  EXPECT_EQ(outcome_times(), first);
  EXPECT_EQ(fs::last_write_time(root_ / "out/study.html"), page_time);

  fs::remove_all(root_ / "out/hands/P2");
  fs::remove(root_ / "out/logs/measure/P2_left.log");  // the first run's, which the wait reads
  add_subject("P4");
  // Killed while COLMAP maps the two hands (SIGTERM to the whole run, as a closed terminal or a
  // cluster's time limit sends it): no outcome is left for them, and the next run measures them
  // from the stages they had finished.
  const pid_t run = start_study(argv_of(reference()), root_ / "killed.log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  const fs::path p2_log = root_ / "out/logs/measure/P2_left.log";
  while (std::chrono::steady_clock::now() < deadline &&
         !(fs::exists(p2_log) && read_file(p2_log).find("poses: running COLMAP") != std::string::npos)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(kill(-run, SIGTERM), 0);
  int status = 0;
  waitpid(run, &status, 0);
  EXPECT_FALSE(fs::exists(root_ / "out/hands/P2/left/outcome.json")) << text("killed.log");
  EXPECT_TRUE(fs::exists(root_ / "out/hands/P2/left/images/.stage.json"));
  ASSERT_EQ(study("run3.log", reference()), 0) << text("run3.log");
  const auto resumed = nlohmann::json::parse(text("out/hands/P2/left/result.json"));
  EXPECT_TRUE(resumed["stages_reused"]["images"].get<bool>());
  EXPECT_FALSE(resumed["stages_reused"]["poses"].get<bool>());
  const auto third = outcome_times();
  ASSERT_EQ(third.size(), 4u);
  EXPECT_EQ(third.at("P1"), first.at("P1"));
  EXPECT_EQ(third.at("P3"), first.at("P3"));
  EXPECT_GT(third.at("P4"), first.at("P3"));
  EXPECT_GT(third.at("P2"), first.at("P2"));
  EXPECT_NE(text("out/study.html").find("5 hands; 4 measured"), std::string::npos);

  // The output folder may not be inside the study.
  std::vector<std::string> inside = {std::string(HS_TEST_BINARY_DIR) + "/handsplatter", "study",
                                     (root_ / "study").string(), "--out",
                                     (root_ / "study/P1/out").string()};
  EXPECT_EQ(run_process(inside, root_ / "inside.log").exit_code, 2);
  EXPECT_NE(text("inside.log").find("inside the study folder"), std::string::npos);
}

}  // namespace
}  // namespace hs::study
