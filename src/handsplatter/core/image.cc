#include "handsplatter/core/image.h"

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"

namespace hs {

namespace {
// Decodes with OpenCV's own warnings silenced: we report the problem ourselves, once.
cv::Mat decode(const std::filesystem::path& path, int flags) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error("image file not found", path.string());
  if (!std::filesystem::is_regular_file(path, ec)) throw Error("not a regular file", path.string());
  if (std::filesystem::file_size(path, ec) == 0) throw Error("image file is empty", path.string());
  bool jpeg = false;
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw Error("cannot open image file (permissions?)", path.string());
    char magic[2] = {};
    jpeg = probe.read(magic, 2) && magic[0] == '\xFF' && magic[1] == '\xD8';
  }
  const auto previous = cv::utils::logging::getLogLevel();
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  cv::Mat image;
  bool known_format = true;
  try {
    known_format = cv::haveImageReader(path.string());
    if (known_format) image = cv::imread(path.string(), flags);
  } catch (const cv::Exception&) {
    image.release();
  }
  cv::utils::logging::setLogLevel(previous);
  if (!known_format) throw Error("not an image format HandSplatter can read", path.string());
  if (image.empty()) throw Error("cannot decode image (corrupt or truncated file)", path.string());
  if (jpeg && !jpeg_is_complete(read_file(path))) {
    throw Error("truncated JPEG: the file ends before the image does (copy it again)", path.string());
  }
  return image;
}

cv::Mat to_8bit(const cv::Mat& image) {
  if (image.depth() == CV_8U) return image;
  cv::Mat out;
  if (image.depth() == CV_16U) {
    image.convertTo(out, CV_8U, 1.0 / 257.0);
  } else {
    // Floating-point files (EXR/HDR) are taken as linear values in [0, 1].
    image.convertTo(out, CV_8U, 255.0);
  }
  return out;
}
}  // namespace

bool jpeg_is_complete(std::string_view bytes) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(bytes[i]); };
  const std::size_t n = bytes.size();
  if (n < 2 || byte(0) != 0xFF || byte(1) != 0xD8) return true;
  std::size_t pos = 2;
  while (pos + 1 < n) {
    if (byte(pos) != 0xFF) return false;  // not at a marker: damaged
    const unsigned char marker = byte(pos + 1);
    if (marker == 0xFF) {                 // fill byte
      ++pos;
      continue;
    }
    if (marker == 0xD9) return true;
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length field
      pos += 2;
      continue;
    }
    if (pos + 3 >= n) return false;
    const std::size_t length = (static_cast<std::size_t>(byte(pos + 2)) << 8) | byte(pos + 3);
    if (length < 2 || pos + 2 + length > n) return false;
    pos += 2 + length;
    // Entropy-coded data stuffs every 0xFF data byte (FF 00), so FF D9 after the first scan's
    // header is the end of the image, wherever later scans (progressive JPEG) put it.
    if (marker == 0xDA) return bytes.find("\xFF\xD9", pos) != std::string_view::npos;
  }
  return false;
}

cv::Mat read_image_rgb(const std::filesystem::path& path) {
  // IMREAD_COLOR applies the EXIF orientation (IMREAD_UNCHANGED would not) and drops alpha.
  cv::Mat bgr = to_8bit(decode(path, cv::IMREAD_COLOR | cv::IMREAD_ANYDEPTH));
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

cv::Mat read_mask(const std::filesystem::path& path) {
  cv::Mat grey = to_8bit(decode(path, cv::IMREAD_GRAYSCALE | cv::IMREAD_ANYDEPTH));
  cv::Mat mask;
  cv::threshold(grey, mask, 127, 255, cv::THRESH_BINARY);
  return mask;
}

void write_image(const std::filesystem::path& path, const cv::Mat& image) {
  cv::Mat out;
  if (image.channels() == 3) {
    cv::cvtColor(image, out, cv::COLOR_RGB2BGR);
  } else {
    out = image;
  }
  write_via_temp_path(path, [&](const std::filesystem::path& tmp) {
    bool ok = false;
    errno = 0;
    try {
      ok = cv::imwrite(tmp.string(), out);
    } catch (const cv::Exception& e) {
      throw Error(std::string("cannot encode image (") + e.what() + ")", path.string());
    }
    // The encoders report only failure; the file system's reason (a full disk) is in errno.
    if (!ok) {
      throw Error(errno ? "cannot write image (" + std::string(std::strerror(errno)) + ")"
                        : std::string("cannot write image (is the disk full?)"),
                  path.string());
    }
  });
}

namespace {
std::string lowercase_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}
}  // namespace

bool has_image_extension(const std::filesystem::path& path) {
  constexpr std::array<std::string_view, 7> kExtensions = {".jpg", ".jpeg", ".png", ".tif",
                                                           ".tiff", ".bmp", ".webp"};
  return std::find(kExtensions.begin(), kExtensions.end(), lowercase_extension(path)) !=
         kExtensions.end();
}

bool has_heif_extension(const std::filesystem::path& path) {
  const std::string ext = lowercase_extension(path);
  return ext == ".heic" || ext == ".heif" || ext == ".hif";
}

std::vector<std::filesystem::path> list_images(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) throw Error("not a folder", folder.string());
  std::vector<std::filesystem::path> images;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && has_image_extension(entry.path())) {
      images.push_back(entry.path());
    }
  }
  if (ec) throw Error("cannot list folder (" + ec.message() + ")", folder.string());
  std::sort(images.begin(), images.end());
  return images;
}

}  // namespace hs
