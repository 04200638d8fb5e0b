#include "handsplatter/video/blur.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>

namespace hs {
namespace {

// (s_F - s_V) / s_F along one axis: `dx`, `dy` is the neighbour's offset.
double axis_blur(const cv::Mat& f, const cv::Mat& b, int dx, int dy) {
  double s_f = 0, s_v = 0;
  for (int y = dy; y < f.rows; ++y) {
    const float* fr = f.ptr<float>(y);
    const float* fp = f.ptr<float>(y - dy);
    const float* br = b.ptr<float>(y);
    const float* bp = b.ptr<float>(y - dy);
    for (int x = dx; x < f.cols; ++x) {
      const double d_f = std::abs(fr[x] - fp[x - dx]);
      const double d_b = std::abs(br[x] - bp[x - dx]);
      s_f += d_f;
      s_v += std::max(0.0, d_f - d_b);
    }
  }
  return s_f > 0 ? (s_f - s_v) / s_f : 1.0;
}

}  // namespace

double blur_metric(const cv::Mat& grey) {
  if (grey.type() != CV_8UC1) throw std::invalid_argument("blur_metric: CV_8UC1 expected");
  if (grey.rows < 2 || grey.cols < 2) return 1.0;
  cv::Mat f;
  grey.convertTo(f, CV_32F);
  cv::Mat vertical, horizontal;
  cv::blur(f, vertical, cv::Size(1, 9), cv::Point(-1, -1), cv::BORDER_REFLECT);
  cv::blur(f, horizontal, cv::Size(9, 1), cv::Point(-1, -1), cv::BORDER_REFLECT);
  return std::max(axis_blur(f, vertical, 0, 1), axis_blur(f, horizontal, 1, 0));
}

}  // namespace hs
