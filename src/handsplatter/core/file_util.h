// Output files that are either complete or absent: content goes to a temporary file beside the
// target, which is renamed over it only after the writer returned and the stream was flushed.
// A crash or an exception leaves no file that looks complete.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace hs {

void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(std::ostream&)>& writer);
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

// For writers that need a file name (OpenCV, COLMAP): `writer(tmp)` writes a temporary path in
// the same folder, which is then renamed to `path`.
void write_via_temp_path(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& tmp)>& writer);

// The whole file as bytes; hs::Error naming the file when it cannot be read.
std::string read_file(const std::filesystem::path& path);

// Whether `path` is `folder` or lies inside it, both resolved first (symbolic links, "..", a
// relative path against the working folder): the check that keeps outputs out of the inputs.
bool is_within(const std::filesystem::path& path, const std::filesystem::path& folder);

// An exclusive lock (flock) on `path`, created when missing, held for the object's lifetime.
// The kernel drops it when the process ends, however it ends (SIGKILL included), so a killed run
// never leaves a stale lock behind. Throws hs::Error(`busy`, path) when another process (or
// another FileLock in this one) holds it, and an hs::Error naming the path when it cannot be
// opened.
class FileLock {
 public:
  FileLock(const std::filesystem::path& path, const std::string& busy);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace hs
