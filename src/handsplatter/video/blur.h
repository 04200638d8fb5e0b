// How blurred an image looks, without a sharp reference: the no-reference blur metric of
// Crété-Roffet, Dolmière, Ladret and Nicolas (2007), "The blur effect: perception and estimation
// with a new no-reference perceptual blur metric", Proc. SPIE 6492. The image is blurred again by
// a 9-tap mean along each axis; a sharp image loses much of its pixel-to-pixel variation to that,
// a blurred one little. 0 is sharp, 1 is as blurred as the re-blur itself; the larger of the
// vertical and horizontal values, so a streak along either axis counts.
#pragma once

#include <opencv2/core.hpp>

namespace hs {

// `grey` CV_8UC1; a flat image (no variation at all) is 1.
double blur_metric(const cv::Mat& grey);

}  // namespace hs
