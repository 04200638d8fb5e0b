// `handsplatter measure`: photos of one hand to its joint angles (paper, Methods A-D), as
// resumable stages in a workspace (pipeline/workspace.h):
//
//   images     the photos, EXIF applied, capped in size (ingest.h); or, given a video, the
//              frames taken from it (video/frames.h)
//   poses      COLMAP, or the user's --colmap / --transforms; undistorted PINHOLE views
//   landmarks  MediaPipe per view, missed views recovered from neighbours and by projection
//   masks      GrabCut from each view's landmarks, or the user's --masks
//   splats     Gaussian splats trained on the views with the masks, or the user's --splat
//   cloud      splat means carved by the masks (the hand point cloud)
//              (both only when needs_cloud(); otherwise absent from the workspace)
//   joints     the 21 points by every triangulation x refinement, with QC
//   results    angles.csv (the default method), angles_all.csv, result.json, PLYs
//
// The photo folder is never written to. Each stage is skipped when its inputs and parameters
// are unchanged. Errors are hs::Error with what and where; the workspace stays for inspection.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "handsplatter/core/describe.h"
#include "handsplatter/goniometry/angles.h"
#include "handsplatter/hands/hand_landmarker.h"
#include "handsplatter/pipeline/joint_estimation.h"
#include "handsplatter/pipeline/view_landmarks.h"
#include "handsplatter/report/measure_result.h"
#include "handsplatter/reconstruct/carve.h"
#include "handsplatter/segment/landmark_grabcut.h"
#include "handsplatter/sfm/colmap_runner.h"
#include "handsplatter/splat/trainer.h"
#include "handsplatter/video/frames.h"

namespace hs {

struct MeasureOptions {
  std::string subject;                 // default: the photo folder's name
  std::optional<Handedness> hand;      // default: MediaPipe's majority vote
  int max_size = 1280;                 // long side of the working images
  VideoOptions video;                  // which frames a video gives (read only for a video)
  // Poses.
  std::optional<std::filesystem::path> colmap_model;
  std::optional<std::filesystem::path> transforms;
  ColmapOptions colmap;                // for a video, wrap is off whatever it says here
  int min_registered = 8;
  // Landmarks.
  hands::HandLandmarkerOptions landmarker;
  bool recover = true;
  RecoveryOptions recovery;
  // Masks.
  std::optional<std::filesystem::path> masks;
  LandmarkGrabCutOptions grabcut;
  // Splats. Trained (and carved into the hand cloud) only when asked for, when a splat file is
  // given or when a chosen method reads the cloud (needs_cloud()): the default method and the
  // hand fit without its cloud term read only landmarks and masks, and training costs more
  // than every other stage but COLMAP (BENCHMARKS.md, measure). With the cloud, angles_all.csv
  // holds every method; without it, the methods that do not read it.
  bool splats = false;
  std::optional<std::filesystem::path> splat_ply;
  // 1000 steps: the joints come from the landmarks first, the cloud refines and checks them,
  // and training is the slowest stage after COLMAP (BENCHMARKS.md, measure).
  splat::TrainOptions train{.iterations = 1000};
  int train_size = 640;                // long side of the training images
  // Carving and joints.
  CarveOptions carve;
  JointEstimationOptions joints;
  Triangulation triangulation = Triangulation::kRobust;
  // The hand fit: one hand of rigid bones fitted to every view at once is nearer the truth than
  // the independently triangulated points and far less moved by small camera changes
  // (BENCHMARKS.md, accuracy and camera sensitivity), and each angle comes with its interval.
  Refinement refinement = Refinement::kHandFit;
  AngleDefinition definition = AngleDefinition::kAnatomical;

  void check() const;
  bool needs_cloud() const;
};
HS_DESCRIBE(MeasureOptions, subject, hand, max_size, video, colmap_model, transforms, colmap, min_registered,
            landmarker, recover, recovery, masks, grabcut, splats, splat_ply, train, train_size, carve,
            joints, triangulation, refinement, definition)

// The stages in order, each with the options its key covers (a file or folder the user brings
// as the digest of its content). Every option is in one stage's parameters: the description
// above cannot miss a member, and the key test walks every option.
struct StageParameters {
  std::string stage;
  nlohmann::json parameters;
};
std::vector<StageParameters> stage_parameters(const MeasureOptions& options);

// The stages' keys in the same order, chained: each covers its stage's parameters and the key
// before it; the first covers `photos_digest` (workspace.h files_digest of the photos). A
// stage whose folder holds its key is reused, so an option reaches its stage and every later
// one and none before.
struct StageKey {
  std::string stage;
  std::string key;
  bool operator==(const StageKey&) const = default;
};
std::vector<StageKey> stage_keys(const MeasureOptions& options, const std::string& photos_digest);

// Runs (or resumes) the whole measurement of a folder of photos or a video file (video_file.h's
// extensions); returns what it wrote to result.json.
MeasureResult run_measure(const std::filesystem::path& photos, const std::filesystem::path& out,
                          const MeasureOptions& options);

}  // namespace hs
