// The report's pictures of one run (report/overlay.h): a few views with the hand mask, that
// view's MediaPipe landmarks and the default method's joints projected into it.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "handsplatter/pipeline/joint_estimation.h"
#include "handsplatter/pipeline/joint_inputs.h"
#include "handsplatter/report/measure_report.h"

namespace hs {

// The first, middle and last of the views where a hand was found: along the paper's arc, the
// palmar, radial (edge-on) and dorsal views. `images` are the registered views' RGB images.
std::vector<ReportFigure> report_figures(const JointInputs& inputs,
                                         const std::vector<cv::Mat>& images,
                                         const HandEstimate& estimate, int max_width = 640);

}  // namespace hs
