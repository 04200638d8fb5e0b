// The repository's reference data for tests (data/testdata/), and a skip for a file a packager
// may strip: the real photos are Pixabay photos (data/testdata/mediapipe/SOURCES.md, terms), so
// a test that reads one skips, naming the file, instead of failing when it is absent. For test
// sources only (it needs GoogleTest and HS_TEST_DATA_DIR, which hs_test defines).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace hs::testdata {

// data/testdata/mediapipe/<file>: the MediaPipe test photos and the official solution's landmarks.
inline std::string mediapipe(const std::string& file) {
  return std::string(HS_TEST_DATA_DIR) + "/mediapipe/" + file;
}

}  // namespace hs::testdata

// Ends the calling test as skipped when `path` does not exist.
#define HS_SKIP_IF_ABSENT(path)                                                              \
  do {                                                                                       \
    const std::string hs_absent_path_ = (path);                                              \
    if (!std::filesystem::exists(hs_absent_path_)) {                                         \
      GTEST_SKIP() << "reference file absent (data/testdata/mediapipe/SOURCES.md): "         \
                   << hs_absent_path_;                                                       \
    }                                                                                        \
  } while (false)
