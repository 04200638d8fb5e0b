// What a browser uploads, decided by its bytes, never by its name or its Content-Type: a JPEG
// or PNG photo (its pixel count read from its header before anything is decoded, so that a
// small file that unpacks into gigabytes, a "PNG bomb", is refused unopened, then decoded
// whole by core's image reader), or a video (MP4/MOV by their ftyp box, Matroska/WebM by their
// EBML header, then opened by the video reader). HEIC, an iPhone's default, is named so that
// the user knows what to change. Stored as `<sha256>.<ext>` in the visit's folder: a client's
// file name is kept only as text.
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace hs::server {

struct UploadLimits {
  std::int64_t max_file_bytes = 64ll << 20;   // a phone's photo is 2-12 MB, a sweep video ~100 MB
  std::int64_t max_video_bytes = 512ll << 20;
  std::int64_t max_pixels = 120'000'000;      // above the largest phone sensors (108 MP)
  int max_files = 60;                          // the method wants 15-30 photos

  // A visit's whole upload: its photos or its video, and the form; at most 2 GiB.
  std::int64_t max_request_bytes() const {
    return std::min<std::int64_t>(std::max(max_files * max_file_bytes, max_video_bytes) + (1 << 20), std::int64_t{2} << 30);
  }
};

struct Sniffed {
  std::string kind;  // "image" or "video"
  std::string extension;  // ".jpg", ".png", ".mp4", ".mkv"
  std::optional<std::int64_t> width, height;  // images
};

// What the bytes are; an hs::Error naming `client_name` and saying why they are refused
// (unknown type, HEIC, too many pixels, a header cut short).
Sniffed sniff_upload(std::string_view bytes, const std::string& client_name, const UploadLimits& limits);

struct StoredFile {
  std::string stored_name, sha256, kind;
  std::int64_t bytes = 0;
};

// Checks, decodes (hs::Error when the image or video does not decode) and writes the bytes
// atomically as folder/<sha256><ext>.
StoredFile store_upload(std::string_view bytes, const std::string& client_name, const std::filesystem::path& folder,
                        const UploadLimits& limits);

}  // namespace hs::server
