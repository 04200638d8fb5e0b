#include "handsplatter/report/hand_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <regex>

namespace hs {
namespace {

using nlohmann::json;

MeasureResult small_result() {
  MeasureResult r;
  std::vector<ResultPoint> points(21);
  for (int i = 0; i < 21; ++i) {
    points[i].position = std::array<double, 3>{0.01 * i, 0.02 * i, 3.0};
    points[i].qc = "ok";
  }
  points[20] = {.qc = "not triangulated"};
  r.default_method = "robust+none+anatomical";
  r.hand_frame = ResultHandFrame{.centroid = {0.1, 0.2, 3.0}, .axis = {1.0, 0.0, 0.0}, .length = 0.5};
  r.points = {{"robust+none", points}};
  r.angles = {{.finger = "index", .joint = "PIP", .angle_deg = 31.6, .qc = "ok"},
              {.finger = "small", .joint = "DIP", .qc = "failed", .why = "few views"},
              {.finger = "thumb", .joint = "IP", .angle_deg = 10.0, .ci95_low = 4.0, .ci95_high = 16.0}};
  return r;
}

json embedded_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"hand3d-data\">";
  const std::size_t start = html.find(open);
  EXPECT_NE(start, std::string::npos);
  const std::size_t end = html.find("</script>", start);
  std::string text = html.substr(start + open.size(), end - start - open.size());
  return json::parse(std::regex_replace(text, std::regex("<\\\\/"), "</"));
}

TEST(HandView, LabelsEveryJointAndThinsTheCloud) {
  ReportCloud cloud;
  for (int i = 0; i < 20000; ++i) {
    cloud.xyz.emplace_back(0.1f + 1e-5f * i, 0.2f, 3.0f);
    cloud.rgb.push_back({200, 150, 120});
  }
  const std::string html = hand_view_section(small_result(), cloud);
  const json data = embedded_data(html);
  ASSERT_EQ(data["joints"].size(), 21u);
  EXPECT_TRUE(data["joints"][20].is_null());
  EXPECT_EQ(data["joints"][1], json({-180, -360, 0}));  // thousandths of the hand's length
  ASSERT_EQ(data["labels"].size(), 3u);
  EXPECT_EQ(data["labels"][0]["landmark"], 6);
  EXPECT_EQ(data["labels"][0]["text"], "index PIP 32\u00b0");
  EXPECT_EQ(data["labels"][1]["text"], "small DIP excluded");
  EXPECT_FALSE(data["labels"][1]["ok"].get<bool>());
  EXPECT_EQ(data["labels"][2]["text"], "thumb IP 10\u00b0 (4 to 16)");
  const std::size_t drawn = data["points"].size() / 3;
  EXPECT_LE(drawn, kMaxViewPoints);
  EXPECT_GT(drawn, kMaxViewPoints / 2);
  EXPECT_EQ(data["colours"].get<std::string>().size(), 6 * drawn);
  EXPECT_EQ(data["colours"].get<std::string>().substr(0, 6), "c89678");
  EXPECT_NE(html.find("(" + std::to_string(drawn) + " of 20000 drawn)"), std::string::npos);
  EXPECT_EQ(data["splats"], "");  // none given
}

// The splats travel as antimatter15's .splat records (32 bytes: position about the hand's centre,
// linear scale, RGBA, rotation w x y z mapped to 0..255), thinned like the points.
TEST(HandView, SplatsAreEncodedAsSplatRecords) {
  ReportCloud cloud;
  cloud.xyz = {Eigen::Vector3f(0.1f, 0.2f, 3.0f)};
  for (std::size_t i = 0; i < 2 * kMaxViewSplats + 1; ++i) {
    cloud.splats.push_back({Eigen::Vector3f(0.6f, 0.2f, 3.0f), Eigen::Vector3f(0.01f, 0.02f, 0.03f),
                            Eigen::Vector4f(2.0f, 0.0f, 0.0f, 0.0f), {10, 20, 30, 200}});
  }
  const std::string html = hand_view_section(small_result(), cloud);
  const std::string text = embedded_data(html)["splats"].get<std::string>();
  // base64 back to bytes (RFC 4648, padded)
  std::vector<std::uint8_t> bytes;
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::uint32_t buffer = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    buffer = (buffer << 6) | static_cast<std::uint32_t>(alphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<std::uint8_t>((buffer >> bits) & 0xff));
    }
  }
  ASSERT_EQ(bytes.size() % 32, 0u);
  EXPECT_EQ(bytes.size() / 32, (2 * kMaxViewSplats + 1 + 2) / 3);  // every third of 2k + 1
  float values[6];
  std::memcpy(values, bytes.data(), sizeof values);
  EXPECT_FLOAT_EQ(values[0], 0.5f);  // 0.6 - the centre's 0.1
  EXPECT_FLOAT_EQ(values[4], 0.02f);
  EXPECT_EQ(bytes[24], 10);
  EXPECT_EQ(bytes[27], 200);
  EXPECT_EQ(bytes[28], 255);  // w = 1 after normalising: 1 * 128 + 128, clamped
  EXPECT_EQ(bytes[29], 128);
  EXPECT_NE(html.find("tick <i>splats</i>"), std::string::npos);
}

TEST(HandView, WithoutACloudSaysHowToGetOneAndWithoutJointsIsLeftOut) {
  const std::string html = hand_view_section(small_result(), {});
  EXPECT_NE(html.find("measure with <code>--splats</code>"), std::string::npos);
  EXPECT_TRUE(embedded_data(html)["points"].empty());
  MeasureResult no_points = small_result();
  no_points.points.clear();
  EXPECT_EQ(hand_view_section(no_points, {}), "");
  // Without the cloud's frame, the joints give it: centred on their mean, twice the palm long.
  MeasureResult no_frame = small_result();
  no_frame.hand_frame.reset();
  const json data = embedded_data(hand_view_section(no_frame, {}));
  EXPECT_EQ(data["joints"].size(), 21u);
  EXPECT_NEAR(data["length"].get<double>(), 2.0 * std::sqrt(0.09 * 0.09 + 0.18 * 0.18), 1e-12);
  EXPECT_NEAR(data["axis"][0].get<double>(), 1.0 / std::sqrt(5.0), 1e-12);
}

// Labels are made from the joint names the view knows, never copied from the input's text.
TEST(HandView, AJointOfAnUnknownNameGetsNoLabel) {
  MeasureResult result = small_result();
  result.angles[0].finger = "</script><b>x";
  const std::string html = hand_view_section(result, {});
  EXPECT_EQ(embedded_data(html)["labels"].size(), 2u);
  EXPECT_EQ(html.find("<b>x"), std::string::npos);
}

}  // namespace
}  // namespace hs
