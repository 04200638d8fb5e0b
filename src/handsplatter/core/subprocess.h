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
};

// Runs argv[0] (looked up on $PATH) with stdout and stderr appended to `log`, with `extra_env`
// added to the environment, and waits for it. Never throws for a failing program: the caller
// decides what a failure means.
ProcessResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& log,
                          const std::vector<std::pair<std::string, std::string>>& extra_env = {});

// The last `lines` lines of a text file (for error messages that quote a tool's log).
std::string tail_of_file(const std::filesystem::path& path, int lines);

}  // namespace hs
