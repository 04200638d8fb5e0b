// Running an external tool (COLMAP) the way a user would from a shell, with its output
// kept in a log file for when it fails.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hs {

// Absolute path of an executable on $PATH (or the path itself when it contains a slash and is
// executable); nullopt when there is none.
std::optional<std::filesystem::path> find_executable(const std::string& name);

struct ProcessResult {
  int exit_code = -1;     // the program's exit status, or 128 + signal when it was killed
  bool started = false;   // false when the program could not be executed at all
  bool timed_out = false; // it ran past the time limit and was stopped (SIGTERM, then SIGKILL)
};

// Runs argv[0] (looked up on $PATH) with stdout and stderr appended to `log` (an empty `log`:
// they stay ours, for a tool whose progress the user watches), with `extra_env`
// added to the environment, and waits for it, at most `timeout_s` seconds when given. Never
// throws for a failing program: the caller decides what a failure means. The program stays in
// our process group, so a Ctrl-C in the terminal stops it with us.
ProcessResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& log,
                          const std::vector<std::pair<std::string, std::string>>& extra_env = {},
                          std::optional<double> timeout_s = std::nullopt);

// The last `lines` lines of a text file (for error messages that quote a tool's log).
std::string tail_of_file(const std::filesystem::path& path, int lines);

}  // namespace hs
