#include "handsplatter/video/video_file.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "handsplatter/core/error.h"

namespace hs {

bool has_video_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".mp4" || ext == ".mov" || ext == ".m4v" || ext == ".mkv" || ext == ".webm" ||
         ext == ".avi";
}

VideoReader::VideoReader(const std::filesystem::path& path) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error("video file not found", path.string());
  if (std::filesystem::file_size(path, ec) == 0) throw Error("the video file is empty", path.string());
  if (!capture_.open(path.string(), cv::CAP_FFMPEG) || !capture_.isOpened()) {
    throw Error("not a video FFmpeg can read (is it whole, and a video?)", path.string());
  }
  capture_.set(cv::CAP_PROP_ORIENTATION_AUTO, 1);
  const double fps = capture_.get(cv::CAP_PROP_FPS);
  if (std::isfinite(fps) && fps > 0.5 && fps < 1000) fps_ = fps;
  const int tag = static_cast<int>(std::lround(capture_.get(cv::CAP_PROP_ORIENTATION_META)));
  rotation_ = ((tag % 360) + 360) % 360;
}

bool VideoReader::next(cv::Mat& rgb, double& time_s) {
  if (!capture_.read(bgr_) || bgr_.empty()) return false;
  ++index_;
  if (bgr_.type() != CV_8UC3) {
    throw Error("frame " + std::to_string(index_) + " is not 8-bit colour", path_.string());
  }
  cv::cvtColor(bgr_, rgb, cv::COLOR_BGR2RGB);
  // The frame's own timestamp (variable-rate phone videos). The decoder's last frames, flushed
  // at the end of a stream with B-frames, come without one: they follow the previous frame by
  // the previous gap (the nominal rate is only the average of a variable one).
  const double ms = capture_.get(cv::CAP_PROP_POS_MSEC);
  if (std::isfinite(ms) && (ms > 0 || index_ == 0) && (index_ == 0 || ms / 1000.0 > last_time_)) {
    time_s = ms / 1000.0;
  } else {
    time_s = last_time_ + (last_gap_ > 0 ? last_gap_ : 1.0 / fps_);
  }
  if (index_ > 0) last_gap_ = time_s - last_time_;
  last_time_ = time_s;
  return true;
}

}  // namespace hs
