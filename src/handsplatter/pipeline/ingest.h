// The photos a run starts from, copied into the workspace as every later stage (COLMAP
// included) must see them: EXIF orientation applied (COLMAP ignores it), the long side capped,
// 8-bit RGB, PNG. The photo folder itself is only read.
//
// Files that are not images, that cannot be decoded, or whose pixels repeat an earlier photo's (a
// copy) are skipped with a warning naming them;
// an empty folder, photos of different sizes, or two photos that would get the same name are
// errors.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace hs {

struct IngestedPhotos {
  std::vector<std::string> names;  // PNG file names in the output folder, sorted
  std::vector<std::filesystem::path> sources;  // the photo each came from
  std::vector<std::string> skipped;  // "<file>: <why>"
  int width = 0, height = 0;         // after the cap
  double scale = 1;                  // output pixels per photo pixel
};

// The photos of `folder` (sorted by name) that ingest() would read, without decoding them.
std::vector<std::filesystem::path> candidate_photos(const std::filesystem::path& folder);

IngestedPhotos ingest_photos(const std::filesystem::path& folder,
                             const std::filesystem::path& out_folder, int max_side);

}  // namespace hs
