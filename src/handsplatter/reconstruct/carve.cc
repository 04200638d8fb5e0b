#include "handsplatter/reconstruct/carve.h"

#include <cmath>

#include "handsplatter/core/error.h"
#include "handsplatter/core/parallel.h"

namespace hs {

void CarveOptions::check() const {
  if (!(min_inside_fraction > 0 && min_inside_fraction <= 1)) {
    throw OptionError("the carving fraction must be in (0, 1]", &min_inside_fraction, "CarveOptions::min_inside_fraction");
  }
  if (min_views < 1) throw OptionError("the carving view count must be at least 1", &min_views, "CarveOptions::min_views");
  if (!(min_opacity >= 0 && min_opacity < 1)) {
    throw OptionError("the opacity floor must be in [0, 1)", &min_opacity, "CarveOptions::min_opacity");
  }
}

std::vector<std::size_t> carve_points(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<float>& opacities,
                                      const std::vector<PosedCamera>& views,
                                      const std::vector<cv::Mat>& masks,
                                      const CarveOptions& options) {
  options.check();
  if (views.size() != masks.size()) throw Error("one mask per view is needed", "carving");
  if (!opacities.empty() && opacities.size() != points.size()) {
    throw Error("one opacity per point is needed", "carving");
  }
  for (std::size_t k = 0; k < views.size(); ++k) {
    if (masks[k].type() != CV_8UC1 || masks[k].cols != views[k].camera.width ||
        masks[k].rows != views[k].camera.height) {
      throw Error("mask " + std::to_string(k) + " is not an 8-bit mask of its camera's size",
                  "carving");
    }
  }
  std::vector<char> keep(points.size(), 0);
  parallel_for(points.size(), [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t i = begin; i < end; ++i) {
      if (!opacities.empty() && opacities[i] < options.min_opacity) continue;
      const Eigen::Vector3d p = points[i].cast<double>();
      int seen = 0;
      int inside = 0;
      for (std::size_t k = 0; k < views.size(); ++k) {
        const auto pixel = project_into_image(views[k], p);
        if (!pixel) continue;
        ++seen;
        const int col = static_cast<int>(std::floor(pixel->x()));
        const int row = static_cast<int>(std::floor(pixel->y()));
        if (masks[k].at<unsigned char>(row, col) != 0) ++inside;
      }
      // The fraction test in integers: inside >= ceil(fraction * seen) without rounding error.
      keep[i] = seen >= options.min_views &&
                inside >= static_cast<int>(std::ceil(options.min_inside_fraction * seen - 1e-9));
    }
  });
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (keep[i]) kept.push_back(i);
  }
  return kept;
}

}  // namespace hs
