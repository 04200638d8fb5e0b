#include "handsplatter/report/html.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <string_view>
#include <vector>

#include "handsplatter/core/error.h"

namespace hs {
namespace {

std::string encode(std::string_view text) {
  return base64_encode({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

// A plain decoder, independent of the encoder, to read the data URIs back.
std::vector<std::uint8_t> decode(std::string_view b64) {
  std::vector<std::uint8_t> out;
  std::uint32_t group = 0;
  int bits = 0;
  for (char c : b64) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    if (v < 0) break;
    group = (group << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((group >> bits) & 0xff));
    }
  }
  return out;
}

TEST(Html, EscapesMarkupAndQuotes) {
  EXPECT_EQ(html_escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
  EXPECT_EQ(html_escape("plain text 12.5"), "plain text 12.5");
}

TEST(Html, Base64MatchesRfc4648Vectors) {
  EXPECT_EQ(encode(""), "");
  EXPECT_EQ(encode("f"), "Zg==");
  EXPECT_EQ(encode("fo"), "Zm8=");
  EXPECT_EQ(encode("foo"), "Zm9v");
  EXPECT_EQ(encode("foob"), "Zm9vYg==");
  EXPECT_EQ(encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(encode("foobar"), "Zm9vYmFy");
  const std::vector<std::uint8_t> high = {0xff, 0xfe, 0x00};
  EXPECT_EQ(base64_encode(high), "//4A");
}

TEST(Html, JpegDataUriDecodesToTheImage) {
  cv::Mat rgb(40, 60, CV_8UC3, cv::Scalar(200, 30, 10));  // R first: a red image
  const std::string uri = jpeg_data_uri(rgb);
  const std::string prefix = "data:image/jpeg;base64,";
  ASSERT_EQ(uri.rfind(prefix, 0), 0u);
  const auto bytes = decode(std::string_view(uri).substr(prefix.size()));
  const cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  EXPECT_EQ(bgr.cols, 60);
  EXPECT_EQ(bgr.rows, 40);
  const cv::Vec3b centre = bgr.at<cv::Vec3b>(20, 30);
  EXPECT_NEAR(centre[2], 200, 8);  // red
  EXPECT_NEAR(centre[0], 10, 8);   // blue
}

TEST(Html, JpegDataUriRefusesNonRgb) {
  EXPECT_THROW(jpeg_data_uri(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0))), Error);
  EXPECT_THROW(jpeg_data_uri(cv::Mat()), Error);
}

}  // namespace
}  // namespace hs
