#include "handsplatter/hands/hands_json.h"

#include <gtest/gtest.h>

#include <sstream>

#include "handsplatter/core/error.h"
#include "handsplatter/core/testing/test_data.h"

namespace hs::hands {
namespace {

ImageLandmarks sample() {
  ImageLandmarks image{"dir/photo 1.jpg", 640, 480, {}};
  for (int h = 0; h < 2; ++h) {
    Hand hand;
    hand.handedness = h == 0 ? Handedness{0, 0.75f, "Left"} : Handedness{1, 0.998f, "Right"};
    for (int i = 0; i < kNumLandmarks; ++i) {
      hand.landmarks[i] = {0.01f * i + h, 0.5f - 0.013f * i, -1.2345e-7f * i};
      hand.world_landmarks[i] = {0.001f * i, -0.002f * i, 0.1f / (i + 1)};
    }
    image.hands.push_back(hand);
  }
  return image;
}

TEST(HandsJson, RoundTripIsExact) {
  const ImageLandmarks in = sample();
  const std::string line = to_json_line(in);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_EQ(line.rfind("{\"image\":\"dir/photo 1.jpg\",\"width\":640,\"height\":480,\"hands\":[{"
                       "\"handedness\":{\"index\":0,\"score\":0.75,\"label\":\"Left\"},"
                       "\"landmarks\":[[",
                       0),
            0u)
      << line.substr(0, 200);
  const ImageLandmarks out = parse_json_line(line, "test");
  EXPECT_EQ(out.image, in.image);
  EXPECT_EQ(out.width, 640);
  EXPECT_EQ(out.height, 480);
  ASSERT_EQ(out.hands.size(), 2u);
  for (std::size_t h = 0; h < 2; ++h) {
    EXPECT_EQ(out.hands[h].handedness.index, in.hands[h].handedness.index);
    EXPECT_EQ(out.hands[h].handedness.score, in.hands[h].handedness.score);
    EXPECT_EQ(out.hands[h].handedness.label, in.hands[h].handedness.label);
    for (int i = 0; i < kNumLandmarks; ++i) {
      // float -> shortest double text -> double -> float is the identity.
      EXPECT_EQ(out.hands[h].landmarks[i], in.hands[h].landmarks[i]);
      EXPECT_EQ(out.hands[h].world_landmarks[i], in.hands[h].world_landmarks[i]);
    }
  }
  const ImageLandmarks none{"x.png", 1, 1, {}};
  EXPECT_EQ(to_json_line(none), R"({"image":"x.png","width":1,"height":1,"hands":[]})");
}

TEST(HandsJson, ReadsTheOracleGoldenFiles) {
  for (const char* file : {"oracle_full.jsonl", "oracle_lite.jsonl"}) {
    HS_SKIP_IF_ABSENT(testdata::mediapipe(file));
    const auto lines = read_landmarks_jsonl(testdata::mediapipe(file));
    ASSERT_EQ(lines.size(), 3u) << file;
    EXPECT_EQ(lines[0].image, "thumbs_up_1920x1280.png");
    EXPECT_EQ(lines[0].width, 1920);
    EXPECT_EQ(lines[0].height, 1280);
    for (const ImageLandmarks& l : lines) {
      ASSERT_EQ(l.hands.size(), 1u) << l.image;
      for (const auto& p : l.hands[0].landmarks) {
        EXPECT_GT(p.x(), 0.f);
        EXPECT_LT(p.x(), 1.f);
      }
    }
  }
}

TEST(HandsJson, ErrorLinesAndMalformedInput) {
  EXPECT_EQ(error_json_line("a.jpg", "cannot decode"),
            R"({"image":"a.jpg","error":"cannot decode"})");
  EXPECT_THROW(parse_json_line(error_json_line("a.jpg", "cannot decode"), "t"), Error);
  const std::string good = to_json_line(sample());
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const std::vector<std::string> bad = {
      "", "[]", "{", R"({"image":1})", replaced("\"width\":640", "\"width\":-640"),
      replaced("\"width\":640", "\"width\":640.5"), replaced("\"height\":480", "\"height\":\"x\""),
      replaced("\"index\":0", "\"index\":2"), replaced("\"label\":\"Left\"", "\"label\":\"Right\""),
      replaced("\"score\":0.75", "\"score\":null"), replaced("[[", "[[1e999,"),
      replaced("[[", "[[1,2,3],["), replaced("\"hands\":[", "\"hands\":[1,"),
      replaced("\"world_landmarks\"", "\"world\"")};
  for (const std::string& line : bad) {
    EXPECT_THROW(parse_json_line(line, "t"), Error) << line.substr(0, 120);
  }
  // Every truncation of a valid line is an error, never a crash.
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_THROW(parse_json_line(std::string_view(good).substr(0, n), "t"), Error) << n;
  }
}

TEST(HandsJson, StreamErrorsNameTheLine) {
  std::istringstream in(to_json_line(sample()) + "\n\n" + "{\"image\":\"b\"}\n");
  try {
    read_landmarks_jsonl(in, "golden.jsonl");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "golden.jsonl line 3");
  }
  EXPECT_THROW(read_landmarks_jsonl(std::filesystem::path("/nonexistent/x.jsonl")), Error);
}

}  // namespace
}  // namespace hs::hands
