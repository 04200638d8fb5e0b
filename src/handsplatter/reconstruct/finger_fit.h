// Refits each finger's joint chain to the hand cloud's surface, so that the angles between bones
// come from the skin rather than from MediaPipe's landmarks (which sit systematically off the
// joints: MCP ~1 cm distal, PIP/DIP a few mm proximal, plus noise; 5-10 degrees of angle error).
//
// Inputs: `cloud`, points on the hand's skin (any world units, e.g. COLMAP's; a shell seen from
// one side is enough; non-finite points are skipped), and the 21 triangulated landmarks in
// MediaPipe order (0 wrist; thumb 1-4 CMC, MCP, IP, tip; index 5-8 MCP, PIP, DIP, tip; middle
// 9-12; ring 13-16; small 17-20), in the same units. Every length in the options is in palm
// lengths, |landmark 9 - landmark 0|, so the fit behaves the same at any world scale and
// orientation.
//
// Model: every bone (segment between consecutive chain joints) is a capsule with its own radius;
// the fingertip landmark is the capsule's surface end, not its axis end. A point belongs to the
// finger whose landmark polyline is nearest (the palm's wrist-to-knuckle segments compete too,
// so touching fingers and the palm do not drag a chain), and to the bone of that chain nearest to
// it. Ceres minimises robust (Huber) point-to-capsule distances plus a weak pull of each joint to
// its landmark, re-assigning points to bones between a few rounds (ICP).
//
// Returns the 21 points with the chains refitted: index..small MCP, PIP, DIP, tip; thumb MCP, IP,
// tip (its CMC is kept as the anchor of the thumb's metacarpal). The wrist, the CMC and every
// finger that could not be fitted stay as given; `reports` (optional) says per finger, thumb
// first, whether it was fitted and why not. Deterministic; pure function, safe to call from
// several threads at once.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "handsplatter/core/describe.h"

namespace hs {

struct FingerFitOptions {
  // Points within this many palm lengths of a finger's landmark chain take part.
  double search_radius = 0.16;
  // Joint positions are pulled to their landmarks with this sigma (palm lengths).
  double prior_sigma = 0.06;
  // Robust (Huber) loss scale on point residuals, palm lengths; also their weight, as a noise sigma.
  double huber = 0.02;
  int min_points_per_bone = 30;  // fewer: that finger is left as the landmarks had it
  int max_iterations = 50;       // Ceres iterations per assignment round
  // hs::UsageError for a value that is not positive (NaN included) or a count below 1.
  void check() const;
};
HS_DESCRIBE(FingerFitOptions, search_radius, prior_sigma, huber, min_points_per_bone, max_iterations)

struct FingerFitReport {
  bool fitted = false;
  int points = 0;  // cloud points that took part
  // Of the point-to-capsule distances after the fit (not fitted: of the landmarks), palm lengths.
  double rms = 0;
  std::string why;  // why the finger was not fitted; empty when it was
};

// hs::Error when the palm length is ~0 or a landmark is not finite; hs::UsageError for bad
// options. An empty or sparse cloud is not an error: those fingers are reported not fitted.
std::array<Eigen::Vector3d, 21> fit_finger_chains(
    const std::vector<Eigen::Vector3f>& cloud, const std::array<Eigen::Vector3d, 21>& landmarks,
    const FingerFitOptions& options, std::array<FingerFitReport, 5>* reports = nullptr);

}  // namespace hs
