// Do a measurement's intervals mean what they say? The share of reference angles inside each
// measured reading's central interval at several nominal levels (a reliability diagram), and
// that diagram as an SVG.
//
// A reading's 95% interval (ci95_low, ci95_high) is taken as normal: at level p its half-width
// is z_p / z_0.975 of the 95% one, about the reading's value. Only pairs whose measured row has
// an interval count.
//
//   const auto levels = interval_coverage(match_tables(reference, measured));
//   std::string svg = reliability_svg(levels);
#pragma once

#include <string>
#include <vector>

#include "handsplatter/stats/angle_table.h"

namespace hs::stats {

struct CoverageLevel {
  double nominal = 0;  // 0.5, 0.8, 0.9, 0.95
  int inside = 0;      // pairs whose reference lies inside the measured interval at that level
  int total = 0;       // pairs with an interval
  double observed() const { return total > 0 ? static_cast<double>(inside) / total : 0.0; }
};

// The levels 50, 80, 90 and 95%.
std::vector<CoverageLevel> interval_coverage(const Matching& matching);

// Observed against nominal coverage, the diagonal for reference; empty when no pair has an interval.
std::string reliability_svg(const std::vector<CoverageLevel>& levels);

}  // namespace hs::stats
