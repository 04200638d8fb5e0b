// The landmark error every view shares, as an interval must carry it.
//
// MediaPipe's 21 points are not joint centres (the MCP sits along the phalanx, a curled finger's
// PIP and DIP on the knuckles) and every view of a hand makes the same error, so the views'
// scatter about the fitted hand, which the fit's covariance holds, cannot show it. Each landmark
// is given a systematic 3-D offset, independent between landmarks and isotropic, whose size
// depends on the kind of point and on how curled its finger is; the hand fit propagates it to
// each angle through the angle's gradient with respect to the joint centres (hand_fit.cc).
//
// The sizes are the RMS of one component of the error of the landmark triangulated through the
// true cameras against the true joint centre, as a share of the hand's palm length (wrist to
// middle MCP), so that they hold for any hand's size and any reconstruction's scale, times one
// factor for the offsets' dependence (shared_error.cc). Both were estimated on the WebXR hand's
// record cohort only (`bench/shared_error.py`, bench/records/2026-12-23/webxr), and coverage is
// reported on MakeHuman's hand, which took no part (BENCHMARKS.md, "Intervals that cover").
#pragma once

#include <array>

namespace hs::handfit {

// Curl classes: the finger's summed flexion (MCP + PIP + DIP; thumb MCP + IP) in degrees below
// 60, from 60 to 150, and from 150 (a fist).
constexpr double kCurlEdgesDeg[2] = {60, 150};

// Landmark `landmark` (MediaPipe's order, 0-20) of a hand whose fingers (thumb..small) are
// curled `finger_curls_deg`: the SD of each component of its shared error, as a share of the
// palm length. A landmark takes its finger's curl, the wrist the hand's most curled finger's.
double shared_error_share(int landmark, const std::array<double, 5>& finger_curls_deg);

}  // namespace hs::handfit
