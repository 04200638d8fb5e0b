#include "handsplatter/server/uploads.h"

#include <array>
#include <fstream>

#include "handsplatter/core/assets.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/image.h"
#include "handsplatter/video/video_file.h"

namespace hs::server {

namespace {

std::uint32_t big_endian(std::string_view b, std::size_t at, int n) {
  std::uint32_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}

bool starts_with(std::string_view bytes, std::string_view magic) { return bytes.substr(0, magic.size()) == magic; }

// The frame size of a JPEG: the first start-of-frame marker (SOF0-SOF15 but DHT, JPG, DAC).
std::optional<std::pair<std::int64_t, std::int64_t>> jpeg_size(std::string_view b) {
  std::size_t at = 2;
  while (at + 4 <= b.size()) {
    if (static_cast<unsigned char>(b[at]) != 0xFF) return std::nullopt;
    const unsigned marker = static_cast<unsigned char>(b[at + 1]);
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) {
      at += 2;
      continue;
    }
    const std::uint32_t length = big_endian(b, at + 2, 2);
    if (length < 2) return std::nullopt;
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (at + 9 > b.size()) return std::nullopt;
      return std::pair<std::int64_t, std::int64_t>{big_endian(b, at + 7, 2), big_endian(b, at + 5, 2)};
    }
    if (marker == 0xDA || marker == 0xD9) return std::nullopt;  // scan or end before any frame
    at += 2 + length;
  }
  return std::nullopt;
}

}  // namespace

Sniffed sniff_upload(std::string_view b, const std::string& client_name, const UploadLimits& limits) {
  const std::string where = "upload \"" + client_name + "\"";
  if (b.empty()) throw Error("the file is empty", where);
  const bool jpeg = starts_with(b, "\xFF\xD8\xFF");
  const bool png = starts_with(b, "\x89PNG\r\n\x1a\n");
  Sniffed s;
  if (jpeg || png) {
    s = {"image", jpeg ? ".jpg" : ".png", {}, {}};
  } else if (b.size() >= 12 && b.substr(4, 4) == "ftyp") {
    const std::string_view brand = b.substr(8, 4);
    if (brand == "heic" || brand == "heix" || brand == "mif1" || brand == "msf1" || brand == "hevc") {
      throw Error("a HEIC photo, which HandSplatter cannot read: set the phone's camera to \"Most Compatible\" "
                  "(JPEG), or export the photos as JPEG",
                  where);
    }
    s = {"video", ".mp4", {}, {}};
  } else if (starts_with(b, "\x1A\x45\xDF\xA3")) {
    s = {"video", ".mkv", {}, {}};
  } else {
    throw Error("not a photo or video HandSplatter reads (JPEG, PNG, MP4/MOV, MKV/WebM)", where);
  }
  const std::int64_t bytes = static_cast<std::int64_t>(b.size());
  const std::int64_t cap = s.kind == "video" ? limits.max_video_bytes : limits.max_file_bytes;
  if (bytes > cap) {
    throw Error("the file has " + std::to_string((bytes + (1 << 19)) >> 20) + " MB, more than the " +
                    std::to_string(cap >> 20) + " MB a " + s.kind + " may have",
                where);
  }
  if (jpeg) {
    const auto size = jpeg_size(b);
    if (!size) throw Error("a JPEG whose header is cut short or damaged (no frame size before the image data)", where);
    s.width = size->first;
    s.height = size->second;
  } else if (png) {
    if (b.size() < 24 || b.substr(12, 4) != "IHDR") throw Error("a PNG whose header is cut short or damaged", where);
    s.width = big_endian(b, 16, 4);
    s.height = big_endian(b, 20, 4);
  }
  if (s.width) {
    if (*s.width <= 0 || *s.height <= 0) throw Error("the image says it has no pixels", where);
    if (*s.width * *s.height > limits.max_pixels) {
      throw Error("the image says it has " + std::to_string(*s.width) + " x " + std::to_string(*s.height) +
                      " pixels, more than the " + std::to_string(limits.max_pixels / 1'000'000) +
                      " megapixels accepted",
                  where);
    }
  }
  return s;
}

StoredFile store_upload(std::string_view bytes, const std::string& client_name, const std::filesystem::path& folder,
                        const UploadLimits& limits) {
  const Sniffed s = sniff_upload(bytes, client_name, limits);
  StoredFile f{.stored_name = {}, .sha256 = sha256_hex_of_bytes(bytes), .kind = s.kind,
               .bytes = static_cast<std::int64_t>(bytes.size())};
  f.stored_name = f.sha256 + s.extension;
  const std::filesystem::path target = folder / f.stored_name;
  write_file_atomic(target, [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
  // Decoded from where it lies, by the readers the measurement will use; a file that does not
  // decode is taken away again.
  try {
    if (s.kind == "image") {
      if (!jpeg_is_complete(bytes)) throw Error("the JPEG is cut short (was it still copying?)", target.string());
      read_image_rgb(target);
    } else {
      VideoReader reader(target);
      cv::Mat frame;
      double t = 0;
      if (!reader.next(frame, t)) throw Error("no frame of the video decodes", target.string());
    }
  } catch (const Error& e) {
    std::filesystem::remove(target);
    throw Error(e.what_part(), "upload \"" + client_name + "\"");
  }
  return f;
}

}  // namespace hs::server
