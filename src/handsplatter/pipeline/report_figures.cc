#include "handsplatter/pipeline/report_figures.h"

#include <set>
#include <string>

#include "handsplatter/report/overlay.h"

namespace hs {

std::vector<ReportFigure> report_figures(const JointInputs& inputs,
                                         const std::vector<cv::Mat>& images,
                                         const HandEstimate& estimate, int max_width) {
  std::vector<std::size_t> found;
  for (std::size_t v = 0; v < inputs.landmarks.size() && v < images.size(); ++v) {
    if (inputs.landmarks[v].found()) found.push_back(v);
  }
  if (found.empty()) return {};
  const std::set<std::size_t> chosen = {found.front(), found[found.size() / 2], found.back()};
  std::vector<ReportFigure> figures;
  for (std::size_t v : chosen) {
    ViewOverlay overlay;
    overlay.image_rgb = images[v];
    if (v < inputs.masks.size()) overlay.mask = inputs.masks[v];
    overlay.landmarks = inputs.landmarks[v].pixels(images[v].cols, images[v].rows);
    int projected = 0;
    for (int l = 0; l < kNumLandmarks; ++l) {
      const PointEstimate& p = estimate.points[l];
      if (!p.triangulated.valid) continue;
      overlay.joints[l] = project_into_image(inputs.registered.views[v], p.position);
      overlay.excluded[l] = p.excluded;
      projected += overlay.joints[l].has_value();
    }
    const std::string source(landmark_source_name(inputs.landmarks[v].source));
    figures.push_back({inputs.registered.names[v],
                       "(view " + std::to_string(v + 1) + " of " +
                           std::to_string(inputs.registered.names.size()) + ", landmarks " +
                           source + ", " + std::to_string(projected) + " joints in view)",
                       draw_overlay(overlay, max_width)});
  }
  return figures;
}

}  // namespace hs
