// A synthetic capture on disk: the photos a user would have, and the exact truth beside them.
//
//   DIR/images/view_000.png ...         the only files a user would have (.jpg with EXIF when the
//                                        capture's realism has a phone camera)
//   DIR/truth/cameras.txt images.txt points3D.txt   COLMAP text model of the true cameras
//   DIR/truth/masks/view_000.png ...     hand pixels (255), same names as the images
//   DIR/truth/joints3d.json              25 rig joints and the 21 MediaPipe-order points, world mm
//   DIR/truth/landmarks2d.json           per view the 21 points projected, with occlusion flags
//   DIR/truth/angles.csv                 subject,hand,finger,joint,angle_deg (flexion, rig.h)
//   DIR/truth/hand_mesh.ply              the posed, smoothed mesh, world mm, skin colours
//   DIR/truth/capture.json               every parameter: seeds, anatomy, pose, realism and what it
//                                        drew per view (exposure, blur, orientation, drift)
//   DIR/truth/view_poses.json            with tremor: each view's own pose (angles, 21 points);
//                                        the truth above is the mean pose
//
// A video capture (`video` set: a continuous sweep, synth/sweep.h) has DIR/NAME.mp4 (H.264 by
// Debian's ffmpeg, with a rotation tag when asked) in place of images/, and its truth is per
// frame: cameras, masks and landmarks named frame_00000.png ... by frame index, as `measure`
// names the frames it takes from a video, and truth/frames.json (each frame's time, motion
// blur and rolling-shutter poses).
//
// The folder is written under a temporary name beside DIR and renamed to DIR only when complete,
// so an interrupted run never leaves a capture that looks whole. DIR must not exist (or be empty).
// The 21 points are the rig's joints (wrist node, thumb CMC/MCP/IP/tip, finger MCP/PIP/DIP/tip);
// see docs/ARCHITECTURE.md for where MediaPipe's own landmarks sit relative to them.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "handsplatter/synth/rig.h"
#include "handsplatter/synth/scene.h"
#include "handsplatter/synth/sweep.h"

namespace hs {

struct CaptureOptions {
  std::string pose = "rest";   // a name of pose_names() (synth/pose.h), or a pose .json file
  double pose_spread_deg = 0;  // each joint drawn around the pose's definition (pose_family)
  std::string anatomy = "default";  // default random child, or an anatomy .json (synth/anatomy.h)
  std::string realism = "studio";   // studio clinic, or factors (synth/realism.h)
  int views = 24;
  int width = 1280, height = 960;
  // The subject (anatomy, pose, skin) and the capture (camera path and camera, lighting, setting,
  // tremor, noise) are seeded apart: the same hand in the same pose photographed twice differs
  // only in its capture seed, which defaults to the subject's.
  std::uint64_t seed = 1;
  std::optional<std::uint64_t> capture_seed;
  Handedness hand = Handedness::kLeft;
  HandMesh model = HandMesh::kWebXR;  // which hand mesh (synth/hand_asset.h)
  int skin_tone = 3;           // 1 very light .. 6 very dark
  double subject_scale = 1.0;  // 0.85 .. 1.15 is the adult range the cohort draws from
  std::string subject = "synthetic";  // the `subject` column of angles.csv
  int samples_per_axis = 3;
  double noise_sigma = 1.5;
  double blur_sigma_px = 0.0;
  int subdivision_levels = 2;
  // A video file name (no folder: it is written in DIR) instead of photos: .mp4, .mov or .mkv.
  std::string video;
  SweepOptions sweep;

  // hs::UsageError naming the option when a value is out of range.
  void validate() const;
};

// The ground-truth angles of a capture, one row per joint as in angles.csv.
struct AngleRow {
  std::string subject, hand, finger, joint;
  double angle_deg;
};

// Renders and writes one capture; returns its angles.csv rows.
std::vector<AngleRow> write_capture(const CaptureOptions& options, const std::filesystem::path& dir);

// One view of truth/landmarks2d.json: the 21 joint centres projected by the true camera (pixels,
// corner origin; none for a point behind the camera) and whether each is hidden from it.
struct TrueViewLandmarks {
  std::string image;
  std::array<std::optional<Eigen::Vector2d>, kNumLandmarks> pixels;
  std::array<bool, kNumLandmarks> occluded{};
};
// A capture's truth/landmarks2d.json as text (`where` names it in errors), or the file itself;
// hs::Error naming it and what is wrong with it.
std::vector<TrueViewLandmarks> parse_true_landmarks(const std::string& text, const std::string& where);
std::vector<TrueViewLandmarks> read_true_landmarks(const std::filesystem::path& file);

// A capture's true 21 points in 3-D (world mm, MediaPipe order): truth/joints3d.json's mean
// pose, and, when the capture has tremor, each view's own (truth/view_poses.json, by image
// name). `view(image)` is that view's, or the mean where the capture has no per-view poses.
// From the files' texts (`view_poses` empty: none; `where` names them in errors) or the truth
// folder; hs::Error naming the file and what is wrong with it.
struct TrueJoints {
  std::array<Eigen::Vector3d, kNumLandmarks> mean;
  std::map<std::string, std::array<Eigen::Vector3d, kNumLandmarks>> per_view;
  const std::array<Eigen::Vector3d, kNumLandmarks>& view(const std::string& image) const;
};
TrueJoints parse_true_joints(const std::string& joints3d, const std::string& view_poses, const std::string& where);
TrueJoints read_true_joints(const std::filesystem::path& truth_dir);

struct CohortOptions {
  int n = 20;
  std::uint64_t seed = 7;
  // clinical: the clinical positions in turn (pose_names() less random, resting twice as often),
  // each in a shuffled order per round; rest: every subject a resting hand; random: every subject
  // a random pose within the normal range of motion.
  std::string mix = "clinical";
  // default: the rig's proportions; random: adults' (size 0.85-1.15); child: children's (size
  // 0.68-0.88, hand length about 125-165 mm against an adult's 185).
  std::string anatomy = "random";
  // Captures of each subject: the first in DIR/subject_01, each further one (the same hand and
  // pose, another capture seed) in DIR/subject_01_retake2 ..., whose rows in truth_angles.csv
  // carry that name, so repeatability is agreement between a subject and its retakes.
  int captures = 1;
  // The first capture to render (1 = all of them): 2 renders only the retakes of a cohort whose
  // first captures exist already, the same subjects and seeds; the cohort's tables list only
  // what was rendered.
  int first_capture = 1;
  // webxr or makehuman: every subject that hand model; mixed: the two in turn (subject_01 WebXR,
  // subject_02 MakeHuman, ...). The model draws nothing from the seeds, so a cohort rendered with
  // another model has the same subjects, poses and cameras.
  std::string model = "webxr";
};

// `n` subjects DIR/subject_01 ... with varied size, anatomy, skin tone, hand and pose (`base`'s
// pose spread around each pose's definition), DIR/truth_angles.csv with every subject's
// rows, and DIR/study.csv, the cohort as a study manifest (subject,hand,photos). `base` supplies views, size, realism and render settings. Written under a temporary name
// and renamed when complete, like one capture.
void write_cohort(const CohortOptions& cohort, const CaptureOptions& base,
                  const std::filesystem::path& dir);

// Landmark l (MediaPipe order) -> rig joint: wrist, thumb 1-4 as is, finger MCP..tip skip the
// rig's metacarpal base nodes.
int rig_joint_of_landmark(int landmark);

std::string angles_csv(const std::vector<AngleRow>& rows);

}  // namespace hs
