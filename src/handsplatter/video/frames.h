// Which frames of a video of a hand to measure from, and taking them: `options.frames` frames
// spread evenly over the sweep (by how far the camera has moved, not by time, so a pause gives
// no run of near-duplicates), each the sharpest frame of its stretch, one in which the hand is
// tracked where there is one, the blur measured on the hand's region (blur.h).
//
//   pass 1  every frame: its motion from the previous one (mean absolute difference of 64-px
//           thumbnails), the hand's box (palm detector, a few times a second, carried to the
//           frames between), the blur inside that box scaled to a fixed size
//   choose  choose_frames below
//   pass 2  the chosen frames decoded again and written as PNG (frame_00123.png, the frame's
//           index), the long side capped, as ingest.h does with photos
//
// Errors (hs::Error naming the video): not a video, no frame decodes, no hand in any frame, the
// hand out of the frame for more than `max_hand_absent` of the video, fewer than `min_frames`
// usable frames. The video itself is only read.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "handsplatter/core/describe.h"

namespace hs {

struct VideoOptions {
  int frames = 24;            // to take, spread over the sweep
  int min_frames = 12;        // fewer usable ones is an error
  double max_blur = 0.45;     // blurrier frames (blur.h, on the hand) are never taken
  double max_hand_absent = 1.0 / 3.0;  // share of the video without the hand that is an error
  double detections_per_second = 6;    // palm detector runs on the frames between

  void check() const;  // hs::UsageError naming the member
};
HS_DESCRIBE(VideoOptions, frames, min_frames, max_blur, max_hand_absent, detections_per_second)

struct FrameScore {
  double motion = 0;  // from the previous frame, any unit (0 for the first)
  bool hand = false;
  double blur = 1;    // 0 sharp .. 1
};

// The indices (ascending) of at most `frames` frames: the sweep's cumulative motion cut into
// `frames` equal stretches, from each the least blurred frame with blur at most `max_blur` that
// lies at least half a stretch beyond the last one taken, a frame with the hand before any
// without (a stretch where the tracker lost the hand still gives a frame: the poses need the
// whole sweep). A video without any motion is cut by frame count instead.
std::vector<int> choose_frames(const std::vector<FrameScore>& scores, const VideoOptions& options);

struct TakenFrame {
  int index = 0;
  double time_s = 0;
  double blur = 0;
  std::string name;  // frame_00123.png
};

struct TakenFrames {
  std::vector<TakenFrame> frames;
  int total_frames = 0;
  double fps = 0, duration_s = 0;
  int rotation_deg = 0;
  int width = 0, height = 0;  // after the cap
  // Stretches of the video in which the hand was not found, seconds [from, to].
  std::vector<std::pair<double, double>> hand_absent;
  double median_blur = 0;  // over the frames with the hand
};

HS_DESCRIBE(TakenFrame, index, time_s, blur, name)
HS_DESCRIBE(TakenFrames, frames, total_frames, fps, duration_s, rotation_deg, width, height,
            hand_absent, median_blur)

TakenFrames take_frames(const std::filesystem::path& video, const std::filesystem::path& out_folder,
                        int max_side, const VideoOptions& options);

}  // namespace hs
