// Training data for a landmark network that puts its 21 points at the joint centres (issue 34):
// each view of a synthetic capture cropped as the landmark model sees a real photo, labelled
// with the true joint centres projected into the crop.
//
// The crop: MediaPipe's own palm detector and hand rect on the rendered view (hands/
// hand_landmarker.h), so the crops have the framing, rotation and errors of a real detection,
// then jittered (a shift, a scale and a turn drawn per crop from a seeded generator) and
// sampled into size x size by the landmark model's own sampler (hands/image_to_tensor.h, edge
// replicated). The labels: truth/landmarks2d.json's joint centres (synth/capture.h) mapped from
// image pixels into crop pixels by the exact inverse of that sampler (corner origin, the centre
// of crop pixel (i, j) at (i + 0.5, j + 0.5)); a point is visible when it is in the image and
// no surface hides it. The fingertips are the rig's tip nodes, or (tips = "skin") where the
// distal phalanx's axis, DIP (thumb IP) -> tip node, leaves the skin of the posed mesh
// (truth/hand_mesh.ply): the end of the finger, where a goniometer's distal arm ends and
// Buchholz's distal segment does, and twice the lever of WebXR's tip nodes, which lie about
// 11 mm short of it. Each view's point is its own pose's tip moved out along its own distal
// axis by the mean pose's distance, projected by the true camera; its visibility is the node's.
//
// Pure apart from reading the capture and running the models. Deterministic for a seed.
// Not linked into handsplatter: the training tools (apps/train) use it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "handsplatter/core/describe.h"
#include "handsplatter/hands/hand_landmarker.h"
#include "handsplatter/hands/image_to_tensor.h"

namespace hs::train {

struct CropOptions {
  int size = 224;                  // the landmark model's input
  double shift = 0.05;             // jitter of the centre, SD in rect sides, along each axis
  double scale = 0.05;             // jitter of the side, SD of its log
  double rotation_deg = 5;         // jitter of the rotation, SD
  int copies = 1;                  // jittered crops per detected hand (the first unjittered)
  std::string tips = "node";       // the fingertips' labels: node (the rig's) or skin (above)
  void check() const;              // hs::UsageError naming the option
};
HS_DESCRIBE(CropOptions, size, shift, scale, rotation_deg, copies, tips)

struct LandmarkCrop {
  std::string capture, image;      // the capture folder's name and the view's file
  cv::Mat rgb;                     // size x size, CV_8UC3, R first
  hands::RotatedRect roi;          // where in the view it was taken (pixels)
  std::array<Eigen::Vector2d, 21> xy{};   // the true joint centres in crop pixels
  std::array<bool, 21> known{};    // projected at all (not behind the camera)
  std::array<bool, 21> visible{};  // in the image and not hidden by a surface
};

// Image pixel -> crop pixel for a crop of `roi` sampled into size x size (the inverse of
// crop_to_tensor's sample positions).
Eigen::Vector2d image_to_crop(const hands::RotatedRect& roi, int size, const Eigen::Vector2d& pixel);

// How far past each digit's tip node (thumb, index, middle, ring, small) its distal axis
// leaves the skin, mm, for the 21 points `joints` of the posed mesh (vertices, faces): the
// first face the ray from the DIP (thumb IP) through the node leaves through (not one it
// enters: the palm or the thumb where a fist's fingers sink into them), less the node's distance.
// Negative where the node lies outside the skin. hs::Error naming `where` and the digit when
// the ray meets no face.
std::array<double, 5> tip_extensions_mm(const std::vector<Eigen::Vector3d>& vertices,
                                        const std::vector<std::array<std::uint32_t, 3>>& faces,
                                        const std::array<Eigen::Vector3d, 21>& joints, const std::string& where);

// A jittered copy of `roi` (the draws in a fixed order from `rng`).
hands::RotatedRect jitter_roi(const hands::RotatedRect& roi, const CropOptions& options,
                              std::mt19937_64& rng);

// The crops of one capture (DIR/images/*, DIR/truth/landmarks2d.json): for every view in which
// the palm detector finds the hand, `copies` crops. Views without a detection give none.
std::vector<LandmarkCrop> capture_crops(const std::filesystem::path& capture,
                                        hands::HandLandmarker& landmarker,
                                        const CropOptions& options, std::mt19937_64& rng);

// OUT/crops/NNNNNN.png and OUT/labels.jsonl (one line a crop: file, capture, image, roi, the 21
// points [x, y] in crop pixels or null, visible flags), numbered from `first`, written whole.
void write_crops(const std::vector<LandmarkCrop>& crops, const std::filesystem::path& out, int first);

}  // namespace hs::train
