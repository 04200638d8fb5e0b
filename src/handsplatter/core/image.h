// Image files in and out. Every stage works on 8-bit RGB (CV_8UC3, R first) or 8-bit masks
// (CV_8UC1, 0 or 255); this is the only place that knows about file formats.
//
// Reading honours EXIF orientation (phones store portrait photos rotated), scales 16-bit to
// 8-bit, expands grey and drops alpha. A file that is missing, empty, not an image format OpenCV
// can decode, or corrupt is an hs::Error naming the file and which of these it is.
#pragma once

#include <filesystem>
#include <string_view>
#include <opencv2/core.hpp>
#include <vector>

namespace hs {

// Whether JPEG bytes hold their whole primary image: the end-of-image marker follows the first
// scan. libjpeg decodes a file cut short without an error (the rest comes out grey), so a photo
// copied half way would otherwise be measured. Bytes that are not a JPEG count as complete
// (other decoders report their own truncation). Never reads past `bytes`.
bool jpeg_is_complete(std::string_view bytes);

cv::Mat read_image_rgb(const std::filesystem::path& path);
// Any non-zero-ish pixel (> 127 after conversion to grey) is hand.
cv::Mat read_mask(const std::filesystem::path& path);

// Written whole or not at all (hs::write_via_temp_path); format from the extension.
// RGB images are CV_8UC3 in R, G, B order; masks and grey images CV_8UC1.
void write_image(const std::filesystem::path& path, const cv::Mat& image);

// Whether the extension is one HandSplatter reads as a photo (.jpg .jpeg .png .tif .tiff .bmp
// .webp, any case).
bool has_image_extension(const std::filesystem::path& path);
// Whether it is a HEIC/HEIF photo (.heic .heif .hif, any case): an iPhone's default, which
// OpenCV from Debian cannot decode, so callers can say what to do instead.
bool has_heif_extension(const std::filesystem::path& path);
// The photos of a folder, sorted by file name, non-images left out.
std::vector<std::filesystem::path> list_images(const std::filesystem::path& folder);

}  // namespace hs
