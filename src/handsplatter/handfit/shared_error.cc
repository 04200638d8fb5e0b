#include "handsplatter/handfit/shared_error.h"

#include <algorithm>
#include <array>
#include <cassert>

namespace hs::handfit {
namespace {

// `bench/shared_error.py COHORT WORKSPACES fit_qc_off.csv --table` on the WebXR record cohort of
// 2026-12-23 (20 subjects, clinic realism, every pose group). A class with fewer than five
// landmarks takes the class below's value (the thumb is never curled 60 deg in that cohort).
constexpr std::array<std::array<double, 3>, 9> kShare = {{
    {0.134, 0.131, 0.131},  // wrist
    {0.039, 0.039, 0.039},  // thumb CMC
    {0.029, 0.029, 0.029},  // thumb MCP
    {0.072, 0.072, 0.072},  // thumb IP
    {0.082, 0.082, 0.082},  // thumb tip
    {0.060, 0.064, 0.054},  // MCP
    {0.059, 0.043, 0.086},  // PIP
    {0.054, 0.048, 0.126},  // DIP
    {0.052, 0.068, 0.145},  // tip
}};

// The table predicts the angles' errors as if the landmarks' offsets were independent; they are
// not (a curled finger's points move dorsal together, so its angles change less than independent
// offsets of that size would bend them), and taken as they are the intervals held 100% of the
// WebXR record's true angles at a median width of 104 deg. One factor scales them: the one that
// makes 95% of that record's intervals hold the truth (bench/coverage.py on bench_rescore's
// tables, BENCHMARKS.md "Intervals that cover"). MakeHuman's record took no part in it.
constexpr double kIndependenceScale = 0.47;

}  // namespace

double shared_error_share(int landmark, const std::array<double, 5>& finger_curls_deg) {
  assert(landmark >= 0 && landmark < 21);
  const double finger_curl_deg = landmark == 0
                                     ? *std::max_element(finger_curls_deg.begin(), finger_curls_deg.end())
                                     : finger_curls_deg[(landmark - 1) / 4];
  const int kind = landmark <= 4 ? landmark : 5 + (landmark - 5) % 4;
  const int curl = (finger_curl_deg >= kCurlEdgesDeg[0]) + (finger_curl_deg >= kCurlEdgesDeg[1]);
  return kIndependenceScale * kShare[kind][curl];
}

}  // namespace hs::handfit
