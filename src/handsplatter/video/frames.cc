#include "handsplatter/video/frames.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "handsplatter/core/assets.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/image.h"
#include "handsplatter/core/log.h"
#include "handsplatter/core/numeric.h"
#include "handsplatter/core/parallel.h"
#include "handsplatter/hands/hand_landmarker.h"
#include "handsplatter/hands/hand_rect.h"
#include "handsplatter/hands/landmark_model.h"
#include "handsplatter/hands/palm_detector.h"
#include "handsplatter/video/blur.h"
#include "handsplatter/video/video_file.h"

namespace hs {
namespace {

// The hand's region is scaled to this long side before its blur is measured, so that the
// measure means the same at every resolution and hand size.
constexpr int kBlurSide = 320;
constexpr int kThumbSide = 64;

std::string frame_file_name(int index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%05d.png", index);
  return buf;
}

// MediaPipe's video graph on the sampled frames: the palm detector while no hand is tracked, then
// the landmark model on the crop from the last frame's landmarks (hand_landmark_tracking_cpu),
// its presence score deciding whether the hand is still there. Grazing views that the palm
// detector alone misses are kept by the tracking.
class HandTracker {
 public:
  HandTracker()
      : palms_(nn::Model::load(asset_path(hands::palm_model_file(hands::ModelComplexity::kFull))),
               thread_count()),
        landmarks_(nn::Model::load(asset_path(hands::landmark_model_file(hands::ModelComplexity::kFull))),
                   thread_count()) {}

  // The hand's box in pixels (the landmarks' bounds, widened by a fifth), or nullopt.
  std::optional<cv::Rect> find(const cv::Mat& rgb) {
    std::optional<hands::Hand> hand;
    if (track_) hand = landmarks_.run(rgb, *track_, kPresence);
    if (!hand) {
      const auto found = palms_.detect(rgb, 0.5f);
      if (!found.empty()) {
        hand = landmarks_.run(rgb, hands::hand_rect_from_palm(found.front(), rgb.cols, rgb.rows), kPresence);
      }
    }
    track_.reset();
    if (!hand) return std::nullopt;
    std::array<Eigen::Vector2d, 21> px;
    double x0 = rgb.cols, y0 = rgb.rows, x1 = 0, y1 = 0;
    for (int i = 0; i < 21; ++i) {
      px[i] = hands::landmark_pixel(*hand, i, rgb.cols, rgb.rows);
      x0 = std::min(x0, px[i].x());
      y0 = std::min(y0, px[i].y());
      x1 = std::max(x1, px[i].x());
      y1 = std::max(y1, px[i].y());
    }
    track_ = hands::rect_from_landmarks(px, rgb.cols, rgb.rows);
    const double mx = 0.1 * (x1 - x0), my = 0.1 * (y1 - y0);
    const cv::Rect box(cv::Point(static_cast<int>(x0 - mx), static_cast<int>(y0 - my)),
                       cv::Point(static_cast<int>(x1 + mx) + 1, static_cast<int>(y1 + my) + 1));
    return box & cv::Rect(0, 0, rgb.cols, rgb.rows);
  }

 private:
  static constexpr float kPresence = 0.5f;  // the solution's min_tracking_confidence
  hands::PalmDetector palms_;
  hands::LandmarkModel landmarks_;
  std::optional<hands::NormalizedRect> track_;
};

double region_blur(const cv::Mat& rgb, const cv::Rect& box) {
  cv::Mat grey;
  cv::cvtColor(box.area() > 0 ? rgb(box) : rgb, grey, cv::COLOR_RGB2GRAY);
  const double scale = static_cast<double>(kBlurSide) / std::max(grey.cols, grey.rows);
  cv::resize(grey, grey, cv::Size(), scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  return blur_metric(grey);
}

cv::Mat thumbnail(const cv::Mat& rgb) {
  cv::Mat grey, small;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  const double scale = static_cast<double>(kThumbSide) / std::max(grey.cols, grey.rows);
  cv::resize(grey, small, cv::Size(), scale, scale, cv::INTER_AREA);
  small.convertTo(small, CV_32F);
  return small;
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", s);
  return buf;
}

}  // namespace

void VideoOptions::check() const {
  if (frames < 3 || frames > 200) throw UsageError("frames to take must be 3..200", "video frames");
  if (min_frames < 3 || min_frames > frames) {
    throw UsageError("the least usable frames must be 3 .. the frames to take", "video min_frames");
  }
  if (!(max_blur > 0 && max_blur <= 1)) throw UsageError("the blur limit is within (0, 1]", "video max_blur");
  if (!(max_hand_absent >= 0 && max_hand_absent <= 1)) {
    throw UsageError("the share of the video without the hand is within 0..1", "video max_hand_absent");
  }
  if (!(detections_per_second > 0 && detections_per_second <= 120)) {
    throw UsageError("palm detections a second must be within (0, 120]", "video detections_per_second");
  }
}

std::vector<int> choose_frames(const std::vector<FrameScore>& scores, const VideoOptions& options) {
  const int n = static_cast<int>(scores.size());
  if (n == 0) return {};
  std::vector<double> along(n, 0.0);
  for (int i = 1; i < n; ++i) along[i] = along[i - 1] + std::max(0.0, scores[i].motion);
  if (!(along.back() > 0)) {
    for (int i = 0; i < n; ++i) along[i] = i;
  }
  const double total = along.back();
  const int k_count = options.frames;
  const double stretch = total / k_count;
  std::vector<int> chosen;
  double last = -std::numeric_limits<double>::infinity();
  int i = 0;
  for (int k = 0; k < k_count; ++k) {
    const double end = k + 1 == k_count ? std::numeric_limits<double>::infinity() : (k + 1) * stretch;
    // The sharpest frame with the hand; in a stretch where the tracker lost it, the sharpest
    // without: COLMAP needs frames along the whole sweep, and the landmarks stage recovers a
    // hand it misses from the neighbouring views.
    int best = -1;
    for (; i < n && along[i] < end; ++i) {
      const FrameScore& s = scores[i];
      if (s.blur > options.max_blur || along[i] < last + 0.5 * stretch) continue;
      const bool better = best < 0 || (s.hand && !scores[best].hand) ||
                          (s.hand == scores[best].hand && s.blur < scores[best].blur);
      if (better) best = i;
    }
    if (best >= 0) {
      chosen.push_back(best);
      last = along[best];
    }
  }
  return chosen;
}

TakenFrames take_frames(const std::filesystem::path& video, const std::filesystem::path& out_folder,
                        int max_side, const VideoOptions& options) {
  options.check();
  if (max_side < 64) throw UsageError("the image size cap is too small", "max_size");
  TakenFrames taken;
  std::vector<FrameScore> scores;
  std::vector<double> times;
  {
    VideoReader reader(video);
    taken.fps = reader.fps();
    taken.rotation_deg = reader.rotation_deg();
    const int stride = std::max(1, static_cast<int>(std::lround(reader.fps() / options.detections_per_second)));
    HandTracker tracker;
    cv::Mat rgb, previous_thumb;
    double t = 0;
    std::optional<cv::Rect> box;  // the hand's, from the last frame that found it
    std::vector<int> detected;    // per sampled frame: 1 hand, 0 none
    std::vector<int> sampled_at;
    while (reader.next(rgb, t)) {
      const int index = reader.frame_index();
      FrameScore s;
      const cv::Mat thumb = thumbnail(rgb);
      if (!previous_thumb.empty() && thumb.size() == previous_thumb.size()) {
        s.motion = cv::norm(thumb, previous_thumb, cv::NORM_L1) / thumb.total();
      }
      previous_thumb = thumb;
      if (index % stride == 0) {
        const auto found = tracker.find(rgb);
        if (found) box = found;  // else the last box stands for the blur's region
        detected.push_back(found ? 1 : 0);
        sampled_at.push_back(index);
      }
      s.blur = region_blur(rgb, box.value_or(cv::Rect()));
      scores.push_back(s);
      times.push_back(t);
      // OpenCV's FFmpeg reader scales every frame to the stream's first size, so a stream
      // whose size changes part way still reads at one size.
      if (index == 0) {
        taken.width = rgb.cols;
        taken.height = rgb.rows;
      }
    }
    taken.total_frames = static_cast<int>(scores.size());
    if (taken.total_frames == 0) throw Error("no frame of the video could be decoded", video.string());
    // A frame between two detections has the hand only when both found it.
    for (int i = 0; i < taken.total_frames; ++i) {
      const int k = i / stride;
      const bool after = k + 1 < static_cast<int>(detected.size()) ? detected[k + 1] == 1 : true;
      scores[i].hand = detected[k] == 1 && (i % stride == 0 || after);
    }
    const double frame_time = 1.0 / taken.fps;
    taken.duration_s = times.back() - times.front() + frame_time;
    double absent = 0;
    for (std::size_t k = 0; k < detected.size(); ++k) {
      if (detected[k]) continue;
      const double from = times[sampled_at[k]];
      const double to = k + 1 < detected.size() ? times[sampled_at[k + 1]] : times.back() + frame_time;
      absent += to - from;
      if (!taken.hand_absent.empty() && std::abs(taken.hand_absent.back().second - from) < 1e-9) {
        taken.hand_absent.back().second = to;
      } else {
        taken.hand_absent.push_back({from, to});
      }
    }
    if (absent >= taken.duration_s - 1e-9) {
        throw Error("no hand in any frame of the video: film the whole hand, filling about half "
                  "the picture",
                  video.string());
    }
    if (absent > options.max_hand_absent * taken.duration_s) {
      std::string spans;
      for (const auto& [from, to] : taken.hand_absent) {
        spans += (spans.empty() ? "" : ", ") + seconds_text(from) + "-" + seconds_text(to) + " s";
      }
      throw Error("the hand is out of the frame for " + seconds_text(absent) + " of " +
                      seconds_text(taken.duration_s) + " s (" + spans +
                      "): keep the whole hand in view while filming round it",
                  video.string());
    }
    std::vector<double> hand_blur;
    for (const FrameScore& s : scores) {
      if (s.hand) hand_blur.push_back(s.blur);
    }
    taken.median_blur = hand_blur.empty() ? 1.0 : median(hand_blur);
  }
  const std::vector<int> chosen = choose_frames(scores, options);
  if (static_cast<int>(chosen.size()) < options.min_frames) {
    char blur[16];
    std::snprintf(blur, sizeof blur, "%.2f", taken.median_blur);
    throw Error("only " + std::to_string(chosen.size()) + " frames are sharp enough (" +
                    std::to_string(options.min_frames) + " needed; the hand's median blur is " +
                    blur + ", the limit " + std::to_string(options.max_blur).substr(0, 4) +
                    "): film more slowly, in more light, or with the phone steadier",
                video.string());
  }
  // Pass 2: the chosen frames, decoded again (holding every frame would not fit in memory).
  const double scale = std::min(1.0, static_cast<double>(max_side) / std::max(taken.width, taken.height));
  const int width = static_cast<int>(std::lround(taken.width * scale));
  const int height = static_cast<int>(std::lround(taken.height * scale));
  VideoReader reader(video);
  cv::Mat rgb;
  double t = 0;
  std::size_t next = 0;
  while (next < chosen.size() && reader.next(rgb, t)) {
    if (reader.frame_index() != chosen[next]) continue;
    if (scale < 1) cv::resize(rgb, rgb, cv::Size(width, height), 0, 0, cv::INTER_AREA);
    TakenFrame f;
    f.index = chosen[next];
    f.time_s = times[static_cast<std::size_t>(f.index)];
    f.blur = scores[static_cast<std::size_t>(f.index)].blur;
    f.name = frame_file_name(f.index);
    write_image(out_folder / f.name, rgb);
    taken.frames.push_back(f);
    ++next;
  }
  if (next < chosen.size()) {
    throw Error("the video decoded to fewer frames the second time (" + std::to_string(reader.frame_index() + 1) +
                    " of " + std::to_string(taken.total_frames) + ")",
                video.string());
  }
  taken.width = width;
  taken.height = height;
  log_info("video: took " + std::to_string(taken.frames.size()) + " of " +
           std::to_string(taken.total_frames) + " frames (" + seconds_text(taken.duration_s) + " s)");
  for (const auto& [from, to] : taken.hand_absent) {
    log_warning("no hand found from " + seconds_text(from) + " to " + seconds_text(to) + " s of " +
                video.string());
  }
  return taken;
}

}  // namespace hs
