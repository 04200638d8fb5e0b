// How far a reconstruction's camera poses are from known ones (a synthetic capture's truth, or a
// calibrated rig's), after the similarity that best maps one onto the other.
//
// Structure from motion fixes poses only up to rotation, translation and scale, so the found
// camera centres are aligned to the truth's by Umeyama's least-squares similarity first. Then,
// per view present in both: the centre error (in the truth's units) and the rotation error (the
// angle of the residual rotation, degrees). Views are matched by file stem, so view_001.png in
// a workspace matches the truth's view_001.jpg. Throws hs::Error when fewer than 3 views match
// or their centres are (near) collinear, where the similarity is undetermined.
#pragma once

#include <string>
#include <vector>

#include "handsplatter/io/colmap_model.h"

namespace hs {

struct ViewPoseError {
  std::string name;  // the found model's image name
  double centre_error = 0;
  double rotation_deg = 0;
};

struct PoseErrorReport {
  std::vector<ViewPoseError> views;   // in the found model's image order
  std::vector<std::string> missing;   // truth images the found model lacks
  double scale = 1;                   // truth units per found unit
  double median_centre_error = 0, max_centre_error = 0;
  double median_rotation_deg = 0, max_rotation_deg = 0;
};

PoseErrorReport compare_poses(const ColmapModel& found, const ColmapModel& truth);

}  // namespace hs
