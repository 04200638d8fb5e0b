// The page a clinician reads after `handsplatter measure`: the joint angles with their QC, how
// the photos fared at each stage, pictures of the measured skeleton on the photos, and how the
// run was made. One self-contained HTML file (report.html in the workspace).
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace hs {

struct ReportFigure {
  std::string title;
  std::string caption;
  cv::Mat image_rgb;  // CV_8UC3
};

// `result` is result.json's content (pipeline/measure.h); a field it lacks is left out of the
// page rather than guessed.
std::string measure_report_html(const nlohmann::json& result,
                                const std::vector<ReportFigure>& figures);

}  // namespace hs
