// How a capture's registered cameras are spread around what they look at: the check that the
// photos can triangulate a hand at all, made before anything measured from them is trusted.
//
// The scene point is the point nearest (least squares) to every camera's optical axis: what the
// photographer aimed at. The arc is the widest angle, seen from it, between two cameras; two
// cameras stand at one position when their centres lie closer than `kSamePositionShare` of the
// median camera-to-scene distance (a stereo pair's frames, a burst from one spot). Units are the
// model's (COLMAP's are arbitrary): only ratios and angles are used.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "handsplatter/reconstruct/posed_camera.h"

namespace hs {

// Centres closer than this share of the cameras' distance to the scene count as one position:
// 5% is 2 cm at a phone's 40 cm, far less than one step of a 180-degree arc of 15-30 photos
// (10-20 cm).
constexpr double kSamePositionShare = 0.05;

struct CaptureSpread {
  int views = 0;
  int positions = 0;    // distinct camera positions
  double arc_deg = 0;   // widest angle between two cameras, seen from the scene point
};

// Needs no fewer than 2 views; with parallel optical axes (no scene point) the arc is 0.
CaptureSpread capture_spread(const std::vector<PosedCamera>& views);

// What is wrong with such a capture, in words a user can act on; nullopt when it can triangulate
// a hand: at least kLeastPositions positions spanning at least kLeastArcDeg (a finger seen from
// directions less than 40 degrees apart triangulates to depth errors several times its
// sideways ones; the paper's protocol walks 180).
constexpr int kLeastPositions = 4;
constexpr double kLeastArcDeg = 40;
std::optional<std::string> capture_problem(const CaptureSpread& spread);

}  // namespace hs
