// Reading a phone's video frame by frame with OpenCV's FFmpeg reader (Debian's libopencv-videoio
// over libavcodec): mp4, mov, mkv, webm, whatever that FFmpeg decodes. The file's rotation tag is
// applied, so a video filmed upright reads upright. Frames come as 8-bit RGB.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace hs {

// .mp4 .mov .m4v .mkv .webm .avi (any case): the files `measure` takes for a video.
bool has_video_extension(const std::filesystem::path& path);

class VideoReader {
 public:
  // hs::Error naming the file when it is missing or FFmpeg cannot open it as a video.
  explicit VideoReader(const std::filesystem::path& path);

  // The next frame (CV_8UC3, R G B) and its time in seconds; false at the end.
  bool next(cv::Mat& rgb, double& time_s);

  double fps() const { return fps_; }          // the file's nominal rate; 30 when it has none
  int rotation_deg() const { return rotation_; }  // the tag that was applied (0, 90, 180, 270)
  int frame_index() const { return index_; }   // of the frame next() returned last

 private:
  std::filesystem::path path_;
  cv::VideoCapture capture_;
  double fps_ = 30;
  int rotation_ = 0;
  int index_ = -1;
  double last_time_ = 0, last_gap_ = 0;  // of the frames returned so far
  cv::Mat bgr_;
};

}  // namespace hs
