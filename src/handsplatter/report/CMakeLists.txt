hs_library(report
  SOURCES html.cc measure_report.cc measure_result.cc overlay.cc study_page.cc hand_view.cc
  DEPS hs::study hs::stats hs::video hs::goniometry hs::core nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs)
hs_test(report SOURCES html_test.cc measure_report_test.cc measure_result_test.cc overlay_test.cc hand_view_test.cc
                       study_page_test.cc DEPS hs::report)
