#include "handsplatter/core/subprocess.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>

#include "handsplatter/core/file_util.h"

namespace hs {
namespace {

TEST(Subprocess, RunsWithEnvironmentAndLogsOutput) {
  const auto log = std::filesystem::temp_directory_path() / "hs_subprocess_test.log";
  std::filesystem::remove(log);
  const auto result =
      run_process({"sh", "-c", "echo out $HS_TEST_VALUE; echo err >&2; exit 3"}, log,
                  {{"HS_TEST_VALUE", "42"}});
  EXPECT_TRUE(result.started);
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_EQ(read_file(log), "out 42\nerr\n");
  EXPECT_EQ(tail_of_file(log, 1), "err\n");
  std::filesystem::remove(log);
}

TEST(Subprocess, MissingProgramIsNotStarted) {
  EXPECT_FALSE(find_executable("hs-no-such-program").has_value());
  EXPECT_TRUE(find_executable("sh").has_value());
  const auto result = run_process({"hs-no-such-program"}, "/dev/null");
  EXPECT_FALSE(result.started);
}

TEST(Subprocess, AProgramPastItsTimeLimitIsStopped) {
  const auto start = std::chrono::steady_clock::now();
  const auto result = run_process({"sh", "-c", "sleep 30"}, "/dev/null", {}, 0.3);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(result.started);
  EXPECT_TRUE(result.timed_out);
  EXPECT_EQ(result.exit_code, 128 + SIGTERM);
  EXPECT_LT(seconds, 5.0);
  // One that ignores SIGTERM is killed.
  const auto stubborn = run_process({"sh", "-c", "trap '' TERM; sleep 30"}, "/dev/null", {}, 0.3);
  EXPECT_TRUE(stubborn.timed_out);
  EXPECT_EQ(stubborn.exit_code, 128 + SIGKILL);
  // Within its limit nothing changes.
  const auto quick = run_process({"sh", "-c", "exit 4"}, "/dev/null", {}, 10.0);
  EXPECT_FALSE(quick.timed_out);
  EXPECT_EQ(quick.exit_code, 4);
}

}  // namespace
}  // namespace hs
