// A phone filming round the hand: one continuous sweep along the capture's arc instead of still
// photos, frame by frame, with what a video adds to a photo.
//
//   - The path is the arc's (synth/scene.h), walked at a speed that starts and ends at rest; the
//     hand-held deviations from the arc (distance, height, aim, roll: the realism's amplitudes)
//     are drawn once a second and joined smoothly (Catmull-Rom), as an arm sways.
//   - The holder's hand shake: small fast turns of the phone, which blur a frame and move it.
//   - Motion blur: each frame is exposed for `shutter_s`; its streak is how far the hand's centre
//     moves in the image meanwhile.
//   - Rolling shutter: the rows are read one after another over `readout_s`, the camera moving.
//   - The live hand, the exposure and the white balance drift smoothly between the once-a-second
//     draws of synth/realism.h (no flicker from frame to frame).
//
// Every frame's camera at its middle row is the truth (a global-shutter fit of the frame sees
// about that pose); the first and last rows' poses go to the renderer.
#pragma once

#include <cstdint>
#include <vector>

#include "handsplatter/synth/realism.h"
#include "handsplatter/synth/renderer.h"
#include "handsplatter/synth/scene.h"

namespace hs {

struct SweepOptions {
  double seconds = 15.0;
  double fps = 30.0;
  double shutter_s = 1.0 / 60.0;  // a phone's exposure indoors at 30 frames a second
  double readout_s = 0.03;        // top row to bottom row; 0 is a global shutter
  // The holder's shake: the peak turn of the phone about each of its axes, from two waves in the
  // 4-11 Hz band of hand-held camera shake and physiological tremor.
  double shake_deg = 0.3;
  // The file's rotation tag (0, 90, 180, 270): the frames are stored turned the other way, as a
  // phone filming upright stores its sensor's landscape frames with a tag.
  int rotation_deg = 0;

  // hs::UsageError naming the member when a value is out of range.
  void check() const;
  int frames() const;
};

struct SweepFrame {
  double time_s = 0;
  View view;  // at the middle row's readout: the truth
  RenderOptions::RollingShutter rows;
  ViewConditions conditions;  // exposure, white balance, motion blur, the hand's drift and pose
};

// `keyframes` are the realism's draws once a second (draw_capture_conditions with one view per
// second of the sweep, plus one); its `arc` is the path and camera.
std::vector<SweepFrame> make_sweep(const HandScene& scene, const CaptureConditions& keyframes,
                                   const SweepOptions& options, std::uint64_t seed);

// How many once-a-second keyframes a sweep of `options` needs.
int sweep_keyframes(const SweepOptions& options);

}  // namespace hs
