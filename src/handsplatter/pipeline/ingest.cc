#include "handsplatter/pipeline/ingest.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/core/log.h"
#include "handsplatter/pipeline/workspace.h"

namespace hs {

std::vector<std::filesystem::path> candidate_photos(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::exists(folder, ec)) throw Error("photo folder not found", folder.string());
  if (!std::filesystem::is_directory(folder, ec)) {
    throw Error("not a folder of photos, nor a video (.mp4, .mov, .m4v, .mkv, .webm, .avi)", folder.string());
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  if (ec) throw Error("cannot list the photo folder (" + ec.message() + ")", folder.string());
  std::sort(files.begin(), files.end());
  return files;
}

namespace {

constexpr const char* kHeifAdvice =
    "HEIC/HEIF photos cannot be read: export them as JPEG (on an iPhone, Settings > Camera > "
    "Formats > Most Compatible takes JPEG from then on)";

}  // namespace

IngestedPhotos ingest_photos(const std::filesystem::path& folder,
                             const std::filesystem::path& out_folder, int max_side) {
  if (max_side < 64) throw UsageError("the image size cap must be at least 64 pixels", std::to_string(max_side));
  IngestedPhotos result;
  int heif = 0;
  std::set<std::string> taken;
  std::map<std::string, std::string> pixels;  // digest of the capped pixels -> the photo
  std::filesystem::path first_photo;
  for (const auto& file : candidate_photos(folder)) {
    if (file.filename().string().front() == '.') continue;  // .DS_Store and friends
    if (!has_image_extension(file)) {
      const bool is_heif = has_heif_extension(file);
      const std::string why = is_heif ? kHeifAdvice : "not an image file";
      result.skipped.push_back(file.string() + ": " + why);
      log_warning("skipping " + file.string() + ": " + why);
      heif += is_heif;
      continue;
    }
    cv::Mat rgb;
    try {
      rgb = read_image_rgb(file);
    } catch (const Error& e) {
      result.skipped.push_back(file.string() + ": " + e.what_part());
      log_warning("skipping " + file.string() + ": " + e.what_part());
      continue;
    }
    if (result.names.empty()) {
      first_photo = file;
      const double scale =
          std::min(1.0, static_cast<double>(max_side) / std::max(rgb.cols, rgb.rows));
      result.scale = scale;
      result.width = static_cast<int>(std::lround(rgb.cols * scale));
      result.height = static_cast<int>(std::lround(rgb.rows * scale));
    } else if (std::lround(rgb.cols * result.scale) != result.width ||
               std::lround(rgb.rows * result.scale) != result.height) {
      throw Error("the photos have different sizes (" + std::to_string(rgb.cols) + "x" +
                      std::to_string(rgb.rows) + " here, " + first_photo.filename().string() +
                      " is another): take them all with one camera setting",
                  file.string());
    }
    const std::string name = file.stem().string() + ".png";
    if (!taken.insert(name).second) {
      throw Error("two photos share the name " + file.stem().string() +
                      " (only the extension differs): rename one",
                  file.string());
    }
    if (rgb.cols != result.width || rgb.rows != result.height) {
      cv::resize(rgb, rgb, cv::Size(result.width, result.height), 0, 0, cv::INTER_AREA);
    }
    // A photo copied twice would be two views from one place: COLMAP cannot place the pair
    // (no baseline) and its landmarks would count twice.
    if (!rgb.isContinuous()) rgb = rgb.clone();
    const auto [same, fresh] =
        pixels.emplace(bytes_digest(rgb.data, rgb.total() * rgb.elemSize()), file.filename().string());
    if (!fresh) {
      const std::string why = "the same photo as " + same->second;
      result.skipped.push_back(file.string() + ": " + why);
      log_warning("skipping " + file.string() + ": " + why);
      continue;
    }
    write_image(out_folder / name, rgb);
    result.names.push_back(name);
    result.sources.push_back(file);
  }
  if (result.names.empty()) {
    throw Error(heif > 0 ? "no readable photos in the folder: " + std::to_string(heif) +
                               " are HEIC/HEIF, " + kHeifAdvice
                         : std::string("no readable photos in the folder (expected .jpg, .png, .tif, ...)"),
                folder.string());
  }
  return result;
}

}  // namespace hs
