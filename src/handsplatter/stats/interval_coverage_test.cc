#include "handsplatter/stats/interval_coverage.h"

#include <gtest/gtest.h>

namespace hs::stats {
namespace {

MatchedPair pair(double reference, double measured, std::optional<double> low, std::optional<double> high) {
  MatchedPair p;
  p.reference = reference;
  p.measured = measured;
  p.measured_low = low;
  p.measured_high = high;
  return p;
}

TEST(IntervalCoverage, CountsTheReferencesInsideEachLevelsInterval) {
  // Readings of 0 with the 95% interval +-1.96 (an SD of 1): the central 50, 80 and 90% ones are
  // +-0.674, +-1.282, +-1.645 (normal quantiles, by hand from the table).
  Matching m;
  for (double r : {0.5, -1.0, 1.5, 1.9, 2.5}) m.pairs.push_back(pair(r, 0, -1.96, 1.96));
  m.pairs.push_back(pair(0.0, 0, std::nullopt, std::nullopt));  // no interval: not counted
  // Asymmetric: 10 with 8 to 16 (below 2, above 6); at 50% below 0.688, above 2.065.
  m.pairs.push_back(pair(11.9, 10, 8, 16));
  const auto levels = interval_coverage(m);
  ASSERT_EQ(levels.size(), 4u);
  const int want[4] = {2, 3, 4, 5};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(levels[k].total, 6) << levels[k].nominal;
    EXPECT_EQ(levels[k].inside, want[k]) << levels[k].nominal;
  }
  EXPECT_DOUBLE_EQ(levels[0].nominal, 0.5);
  EXPECT_DOUBLE_EQ(levels[3].nominal, 0.95);
  const std::string svg = reliability_svg(levels);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  std::size_t circles = 0;
  for (auto at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(circles, 4u);
  EXPECT_NE(svg.find("95% interval: 5 of 6"), std::string::npos);
}

TEST(IntervalCoverage, NoIntervalsNoDiagram) {
  Matching m;
  m.pairs.push_back(pair(1, 2, std::nullopt, std::nullopt));
  const auto levels = interval_coverage(m);
  EXPECT_EQ(levels[0].total, 0);
  EXPECT_EQ(reliability_svg(levels), "");
}

}  // namespace
}  // namespace hs::stats
