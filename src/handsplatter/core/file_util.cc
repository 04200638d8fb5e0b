#include "handsplatter/core/file_util.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "handsplatter/core/error.h"

namespace hs {

namespace {
std::filesystem::path temp_path_for(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  // Keep the extension last: OpenCV picks the encoder from it.
  return path.parent_path() / ("." + path.stem().string() + ".tmp" + std::to_string(getpid()) +
                               "_" + std::to_string(counter++) + path.extension().string());
}

void commit(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw Error("cannot write file (" + ec.message() + ")", path.string());
  }
}
}  // namespace

void write_via_temp_path(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path&)>& writer) {
  const std::filesystem::path tmp = temp_path_for(path);
  try {
    writer(tmp);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  commit(tmp, path);
}

void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(std::ostream&)>& writer) {
  write_via_temp_path(path, [&](const std::filesystem::path& tmp) {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot create file (" + std::string(std::strerror(errno)) + ")", path.string());
    writer(out);
    out.close();
    if (!out) {
      throw Error(errno ? "cannot write file (" + std::string(std::strerror(errno)) + ")"
                        : std::string("cannot write file (is the disk full?)"),
                  path.string());
    }
  });
}

void write_text_atomic(const std::filesystem::path& path, const std::string& text) {
  write_file_atomic(path, [&](std::ostream& out) { out << text; });
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open file", path.string());
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Error("cannot read file", path.string());
  return std::move(buffer).str();
}

bool is_within(const std::filesystem::path& path, const std::filesystem::path& folder) {
  const std::filesystem::path p = std::filesystem::weakly_canonical(path);
  const std::filesystem::path f = std::filesystem::weakly_canonical(folder);
  return std::mismatch(f.begin(), f.end(), p.begin(), p.end()).first == f.end();
}

FileLock::FileLock(const std::filesystem::path& path, const std::string& busy) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(std::string("cannot open the lock file (") + std::strerror(errno) + ")", path.string());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) throw Error(busy, path.parent_path().string());
    throw Error(std::string("cannot lock (") + std::strerror(error) + ")", path.string());
  }
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the only descriptor releases the lock
}

}  // namespace hs
