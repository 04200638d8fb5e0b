#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/core/subprocess.h"
#include "handsplatter/synth/capture.h"
#include "handsplatter/video/blur.h"
#include "handsplatter/video/frames.h"
#include "handsplatter/video/video_file.h"

namespace hs {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hs_video_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

cv::Mat noise_image(int w, int h, int seed) {
  cv::Mat img(h, w, CV_8UC1);
  cv::randu(img, cv::Scalar(0), cv::Scalar(256));
  cv::theRNG().state = static_cast<std::uint64_t>(seed);
  // Edges at several scales, like a textured scene.
  cv::Mat coarse;
  cv::resize(img(cv::Rect(0, 0, w / 8, h / 8)), coarse, img.size(), 0, 0, cv::INTER_NEAREST);
  cv::addWeighted(img, 0.3, coarse, 0.7, 0, img);
  return img;
}

TEST(Blur, GrowsWithGaussianBlurAndMotionBlur) {
  const cv::Mat sharp = noise_image(320, 240, 1);
  double last = blur_metric(sharp);
  EXPECT_LT(last, 0.3);
  for (double sigma : {0.7, 1.5, 3.0, 6.0}) {
    cv::Mat b;
    cv::GaussianBlur(sharp, b, cv::Size(0, 0), sigma);
    const double value = blur_metric(b);
    EXPECT_GT(value, last) << "sigma " << sigma;
    last = value;
  }
  EXPECT_GT(last, 0.6);
  // A horizontal streak counts though the vertical detail is untouched.
  cv::Mat streak;
  cv::blur(sharp, streak, cv::Size(9, 1));
  EXPECT_GT(blur_metric(streak), blur_metric(sharp) + 0.3);
  EXPECT_DOUBLE_EQ(blur_metric(cv::Mat(50, 50, CV_8UC1, cv::Scalar(128))), 1.0);
  EXPECT_DOUBLE_EQ(blur_metric(cv::Mat(1, 50, CV_8UC1, cv::Scalar(128))), 1.0);
}

std::vector<FrameScore> steady(int n) {
  std::vector<FrameScore> s(n);
  for (int i = 0; i < n; ++i) s[i] = {i == 0 ? 0.0 : 1.0, true, 0.2};
  return s;
}

TEST(ChooseFrames, SpreadsEvenlyOverASteadySweep) {
  VideoOptions o;
  o.frames = 10;
  const auto chosen = choose_frames(steady(300), o);
  ASSERT_EQ(chosen.size(), 10u);
  for (std::size_t k = 1; k < chosen.size(); ++k) {
    EXPECT_NEAR(chosen[k] - chosen[k - 1], 30, 15);
  }
}

TEST(ChooseFrames, TakesTheSharpestOfEachStretch) {
  VideoOptions o;
  o.frames = 5;
  auto s = steady(100);
  s[37].blur = 0.05;  // stretch 1 (frames 20-39)
  s[61].blur = 0.04;  // stretch 3
  const auto chosen = choose_frames(s, o);
  EXPECT_NE(std::find(chosen.begin(), chosen.end(), 37), chosen.end());
  EXPECT_NE(std::find(chosen.begin(), chosen.end(), 61), chosen.end());
}

TEST(ChooseFrames, APauseGivesNoRunOfDuplicates) {
  VideoOptions o;
  o.frames = 10;
  auto s = steady(200);
  for (int i = 50; i < 150; ++i) s[i].motion = 0;  // the camera stood still for half the video
  const auto chosen = choose_frames(s, o);
  int in_pause = 0;
  for (int i : chosen) in_pause += i > 50 && i < 150;
  EXPECT_LE(in_pause, 1);
  EXPECT_GE(chosen.size(), 9u);
}

TEST(ChooseFrames, PrefersTheHandNeverTakesABlurredFrameAndCoversTheWholeSweep) {
  VideoOptions o;
  o.frames = 8;
  auto s = steady(160);
  for (int i = 0; i < 160; ++i) {
    if (i % 3 == 0) s[i] = {1.0, false, 0.1};  // the sharpest, but the tracker lost the hand
    if (i % 3 == 1) s[i].blur = 0.9;
    if (i % 3 == 2) s[i].blur = 0.3;
  }
  auto chosen = choose_frames(s, o);
  EXPECT_EQ(chosen.size(), 8u);
  for (int i : chosen) EXPECT_EQ(i % 3, 2) << i;
  // Where no frame of a stretch has the hand, its sharpest frame still keeps the sweep whole.
  for (auto& f : s) f.hand = false;
  chosen = choose_frames(s, o);
  EXPECT_EQ(chosen.size(), 8u);
  for (int i : chosen) EXPECT_EQ(i % 3, 0) << i;
  for (auto& f : s) f.blur = 0.95;
  EXPECT_TRUE(choose_frames(s, o).empty());
}

TEST(ChooseFrames, AStillVideoIsCutByFrameCount) {
  VideoOptions o;
  o.frames = 4;
  auto s = steady(40);
  for (auto& f : s) f.motion = 0;
  const auto chosen = choose_frames(s, o);
  ASSERT_EQ(chosen.size(), 4u);
  EXPECT_LT(chosen.front(), 10);
  EXPECT_GE(chosen.back(), 30);
}

// A short, small synthetic sweep (real renderer, real ffmpeg), made once for the tests below.
class VideoFile : public ::testing::Test {
 protected:
  static fs::path clip(int rotation) {
    static std::map<int, fs::path> made;  // rendered once per run, never reused from an old one
    if (made.count(rotation)) return made[rotation];
    const fs::path dir = fs::temp_directory_path() / ("hs_video_clip_" + std::to_string(rotation));
    fs::remove_all(dir);
    CaptureOptions o;
    o.width = 480;
    o.height = 360;
    o.samples_per_axis = 2;
    o.realism = "handheld";
    o.video = "sweep.mp4";
    o.sweep.seconds = 2;
    o.sweep.fps = 10;
    o.sweep.rotation_deg = rotation;
    write_capture(o, dir);
    return made[rotation] = dir;
  }
};

TEST_F(VideoFile, ReadsEveryFrameUprightWithItsTime) {
  const fs::path plain = clip(0) / "sweep.mp4", turned = clip(90) / "sweep.mp4";
  VideoReader a(plain), b(turned);
  EXPECT_NEAR(a.fps(), 10, 1e-6);
  EXPECT_EQ(a.rotation_deg(), 0);
  EXPECT_EQ(b.rotation_deg(), 90);
  cv::Mat fa, fb;
  double ta = 0, tb = 0;
  int n = 0;
  while (a.next(fa, ta)) {
    ASSERT_TRUE(b.next(fb, tb));
    EXPECT_EQ(fa.size(), cv::Size(480, 360));
    ASSERT_EQ(fb.size(), fa.size()) << "the rotation tag is applied";
    EXPECT_NEAR(ta, n / 10.0, 1e-3);
    // The same picture up to the encoder's loss: the tag undid the stored quarter turn.
    cv::Mat d;
    cv::absdiff(fa, fb, d);
    EXPECT_LT(cv::mean(d)[0], 6.0) << "frame " << n;
    ++n;
  }
  EXPECT_EQ(n, 20);
  EXPECT_FALSE(b.next(fb, tb));
}

TEST_F(VideoFile, TakesSharpFramesWithTheHandAndNamesThemByIndex) {
  const fs::path out = scratch("take");
  VideoOptions o;
  o.frames = 8;
  o.min_frames = 6;
  const TakenFrames t = take_frames(clip(0) / "sweep.mp4", out, 240, o);
  EXPECT_EQ(t.total_frames, 20);
  EXPECT_NEAR(t.duration_s, 2.0, 1e-6);
  // The tracker may lose the hand for a moment over the top of the arc, not longer.
  double absent = 0;
  for (const auto& [from, to] : t.hand_absent) absent += to - from;
  EXPECT_LE(absent, 0.4);
  EXPECT_EQ(t.width, 240);
  EXPECT_EQ(t.height, 180);
  ASSERT_GE(t.frames.size(), 6u);
  for (std::size_t k = 0; k < t.frames.size(); ++k) {
    const TakenFrame& f = t.frames[k];
    if (k > 0) {
      EXPECT_GT(f.index, t.frames[k - 1].index);
    }
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", f.index);
    EXPECT_EQ(f.name, name);
    EXPECT_NEAR(f.time_s, f.index / 10.0, 1e-3);
    EXPECT_LE(f.blur, o.max_blur);
    const cv::Mat img = read_image_rgb(out / f.name);
    EXPECT_EQ(img.size(), cv::Size(240, 180));
  }
  EXPECT_LT(t.median_blur, 0.35);
}

// Copies the video `from` into an MJPEG .avi at `to` (OpenCV's own writer), each frame through `edit`.
template <class Edit>
fs::path rewrite(const fs::path& from, const fs::path& to, Edit edit) {
  VideoReader in(from);
  cv::VideoWriter out(to.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                      cv::Size(480, 360));
  EXPECT_TRUE(out.isOpened());
  cv::Mat rgb, bgr;
  double t = 0;
  while (in.next(rgb, t)) {
    edit(in.frame_index(), rgb);
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    out.write(bgr);
  }
  return to;
}

// take_frames of `video` into a fresh `out` fails with an hs::Error whose message holds every
// one of `texts`, and leaves `out` empty.
void expect_refused(const fs::path& video, const fs::path& out, const std::vector<std::string>& texts) {
  fs::create_directories(out);
  VideoOptions o;
  o.frames = 8;
  o.min_frames = 4;
  try {
    take_frames(video, out, 480, o);
    ADD_FAILURE() << "expected an error for " << video;
  } catch (const Error& e) {
    for (const std::string& text : texts) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(fs::is_empty(out));
}

TEST_F(VideoFile, HandLeavingTheFrameIsAnErrorNamingWhen) {
  const fs::path dir = scratch("absent");
  const fs::path video = rewrite(clip(0) / "sweep.mp4", dir / "absent.avi", [](int i, cv::Mat& rgb) {
    if (i >= 10) rgb.setTo(cv::Scalar(140, 120, 100));  // the camera turned away from the hand
  });
  expect_refused(video, dir / "out", {"out of the frame for 1.0 of 2.0 s (1.0-2.0 s)", "absent.avi"});
  const fs::path none = rewrite(clip(0) / "sweep.mp4", dir / "none.avi",
                                [](int, cv::Mat& rgb) { rgb.setTo(cv::Scalar(140, 120, 100)); });
  expect_refused(none, dir / "blank", {"no hand in any frame"});
}

TEST_F(VideoFile, ABlurredVideoIsAnErrorSayingWhatToDo) {
  const fs::path dir = scratch("blurred");
  const fs::path video = rewrite(clip(0) / "sweep.mp4", dir / "blurred.avi", [](int, cv::Mat& rgb) {
    cv::GaussianBlur(rgb, rgb, cv::Size(0, 0), 4.0);
  });
  expect_refused(video, dir / "out", {"frames are sharp enough", "film more slowly"});
}

// A phone's variable frame rate: frames 0-2, 10-12, ... of a 30 fps source, then every frame,
// each stored with its own timestamp (ffmpeg -fps_mode vfr). Each frame's time is its own, not
// its index over the average rate (16 fps here).
TEST(VideoReader, AVariableFrameRateGivesEachFrameItsOwnTime) {
  const fs::path dir = scratch("vfr");
  ASSERT_TRUE(find_executable("ffmpeg"));
  const ProcessResult made = run_process(
      {"ffmpeg", "-v", "error", "-y", "-f", "lavfi", "-i", "testsrc=size=160x120:rate=30", "-t", "3",
       "-vf", "select='lt(mod(n\\,10)\\,3)+gt(n\\,60)'", "-fps_mode", "vfr", "-c:v", "libx264",
       "-pix_fmt", "yuv420p", (dir / "vfr.mp4").string()},
      dir / "ffmpeg.log");
  ASSERT_EQ(made.exit_code, 0) << tail_of_file(dir / "ffmpeg.log", 5);
  std::vector<int> kept;
  for (int n = 0; n < 90; ++n) {
    if (n % 10 < 3 || n > 60) kept.push_back(n);
  }
  VideoReader reader(dir / "vfr.mp4");
  cv::Mat frame;
  double t = 0;
  std::size_t i = 0;
  for (; reader.next(frame, t); ++i) {
    ASSERT_LT(i, kept.size());
    EXPECT_NEAR(t, kept[i] / 30.0, 1e-3) << "frame " << i;
  }
  EXPECT_EQ(i, kept.size());
  fs::remove_all(dir);
}

TEST(VideoReader, RefusesWhatIsNotAVideo) {
  const fs::path dir = scratch("bad");
  std::ofstream(dir / "notes.mp4") << "not a video at all\n";
  std::ofstream(dir / "empty.mp4");
  {
    const cv::Mat img(64, 64, CV_8UC3, cv::Scalar(1, 2, 3));
    write_image(dir / "photo.png", img);
    fs::copy_file(dir / "photo.png", dir / "photo.mov");
  }
  for (const char* name : {"notes.mp4", "empty.mp4", "missing.mp4"}) {
    try {
      VideoReader r(dir / name);
      FAIL() << name;
    } catch (const Error& e) {
      EXPECT_NE(e.where().find(name), std::string::npos) << e.what();
    }
  }
  // A still image in a video's clothing opens as one frame at most; never a crash.
  try {
    VideoReader r(dir / "photo.mov");
    cv::Mat f;
    double t;
    int n = 0;
    while (r.next(f, t)) ++n;
    EXPECT_LE(n, 1);
  } catch (const Error&) {
  }
  EXPECT_TRUE(has_video_extension("a/B.MP4"));
  EXPECT_TRUE(has_video_extension("x.webm"));
  EXPECT_FALSE(has_video_extension("x.jpg"));
}

}  // namespace
}  // namespace hs
