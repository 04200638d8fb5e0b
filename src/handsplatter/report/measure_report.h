// The page a clinician reads after `handsplatter measure`: the joint angles with their QC, how
// the photos fared at each stage, pictures of the measured skeleton on the photos, and how the
// run was made, and the hand in 3-D. One self-contained HTML file (report.html in the workspace).
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "handsplatter/report/hand_view.h"
#include "handsplatter/report/measure_result.h"

namespace hs {

struct ReportFigure {
  std::string title;
  std::string caption;
  cv::Mat image_rgb;  // CV_8UC3
};

// `result`: what measure wrote to result.json; a stage summary it lacks is left out of the page
// rather than guessed. `cloud`: the hand cloud for the 3-D view (hand_view.h), may be empty.
std::string measure_report_html(const MeasureResult& result,
                                const std::vector<ReportFigure>& figures,
                                const ReportCloud& cloud = {});

}  // namespace hs
