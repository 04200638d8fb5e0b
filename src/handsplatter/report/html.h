// Pieces of a self-contained HTML page: escaped text and images embedded as data URIs, so a
// report is one file that can be opened, mailed or archived without its workspace.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <string_view>

namespace hs {

// Text safe inside an element or a quoted attribute (& < > " ').
std::string html_escape(std::string_view text);
// RFC 4648 base64 with padding.
std::string base64_encode(std::span<const std::uint8_t> bytes);
// An 8-bit RGB image (CV_8UC3, R first) as a "data:image/jpeg;base64,..." URI.
std::string jpeg_data_uri(const cv::Mat& rgb, int quality = 85);

}  // namespace hs
