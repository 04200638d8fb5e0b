#include "handsplatter/stats/interval_coverage.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "handsplatter/stats/distributions.h"

namespace hs::stats {

std::vector<CoverageLevel> interval_coverage(const Matching& matching) {
  const double z95 = normal_quantile(0.975);
  std::vector<CoverageLevel> levels;
  for (double nominal : {0.5, 0.8, 0.9, 0.95}) {
    CoverageLevel level{.nominal = nominal};
    const double scale = normal_quantile(0.5 + nominal / 2) / z95;
    for (const MatchedPair& p : matching.pairs) {
      if (!p.measured_low || !p.measured_high) continue;
      ++level.total;
      const double below = (p.measured - *p.measured_low) * scale;
      const double above = (*p.measured_high - p.measured) * scale;
      level.inside += p.reference >= p.measured - below && p.reference <= p.measured + above;
    }
    levels.push_back(level);
  }
  return levels;
}

std::string reliability_svg(const std::vector<CoverageLevel>& levels) {
  if (levels.empty() || levels.front().total == 0) return "";
  constexpr double kSize = 320, kMargin = 48;
  // Nominal from 40% to 100% across, observed from 0 to 100% up.
  auto x = [&](double v) { return kMargin + (v - 0.4) / 0.6 * (kSize - 2 * kMargin); };
  auto y = [&](double v) { return kSize - kMargin - v * (kSize - 2 * kMargin); };
  auto f = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", v);
    return std::string(text);
  };
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kSize << "\" height=\"" << kSize
      << "\" font-family=\"sans-serif\" font-size=\"11\" role=\"img\" aria-label=\"reliability "
         "diagram: nominal against observed coverage of the intervals\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (double t : {0.0, 0.2, 0.4, 0.6, 0.8, 1.0}) {
    out << "<line x1=\"" << f(kMargin) << "\" x2=\"" << f(kSize - kMargin) << "\" y1=\"" << f(y(t))
        << "\" y2=\"" << f(y(t)) << "\" stroke=\"#eee\"/>\n<text x=\"" << f(kMargin - 6) << "\" y=\""
        << f(y(t) + 4) << "\" text-anchor=\"end\">" << std::lround(100 * t) << "%</text>\n";
  }
  for (double t : {0.4, 0.6, 0.8, 1.0}) {
    out << "<text x=\"" << f(x(t)) << "\" y=\"" << f(kSize - kMargin + 16) << "\" text-anchor=\"middle\">"
        << std::lround(100 * t) << "%</text>\n";
  }
  out << "<line x1=\"" << f(x(0.4)) << "\" y1=\"" << f(y(0.4)) << "\" x2=\"" << f(x(1)) << "\" y2=\""
      << f(y(1)) << "\" stroke=\"#999\" stroke-dasharray=\"4 3\"/>\n"
      << "<text x=\"" << f(kSize / 2) << "\" y=\"" << f(kSize - 10) << "\" text-anchor=\"middle\">nominal "
         "coverage</text>\n<text x=\"12\" y=\"" << f(kSize / 2) << "\" text-anchor=\"middle\" "
         "transform=\"rotate(-90 12 " << f(kSize / 2) << ")\">reference inside the interval</text>\n";
  out << "<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\" points=\"";
  for (const CoverageLevel& l : levels) out << f(x(l.nominal)) << "," << f(y(l.observed())) << " ";
  out << "\"/>\n";
  for (const CoverageLevel& l : levels) {
    out << "<circle cx=\"" << f(x(l.nominal)) << "\" cy=\"" << f(y(l.observed()))
        << "\" r=\"3.5\" fill=\"#1f77b4\"><title>" << std::lround(100 * l.nominal) << "% interval: "
        << l.inside << " of " << l.total << "</title></circle>\n";
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace hs::stats
