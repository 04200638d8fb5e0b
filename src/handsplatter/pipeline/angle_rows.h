// Joint angles from estimated hand points, as the rows of angles.csv: one row per measured joint
// (goniometry/hand_model.h), each with its verdict (handfit::Verdict): ok and wide rows carry a
// value (wide: its interval wider than the hand fit's max_interval_deg), a failed one keeps its
// row with no value and the reason.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "handsplatter/goniometry/angles.h"
#include "handsplatter/pipeline/joint_estimation.h"

namespace hs {

struct MeasuredAngle {
  std::string subject;
  Handedness hand = Handedness::kRight;
  JointId joint;
  std::optional<double> angle_deg;  // empty when failed
  std::optional<double> ci95_low, ci95_high;  // the hand fit's 95% interval, when it gives one
  // The interval's two parts (SDs, degrees): the views' scatter and the error they all share.
  std::optional<double> sd_views_deg, sd_shared_deg;
  std::string method;               // e.g. "robust+hillclimb+anatomical"
  int views = 0;                    // fewest views behind any point the angle uses
  handfit::Verdict qc = handfit::Verdict::kFailed;
  std::string why;                  // why wide or failed; empty when ok
};

std::string method_name(Triangulation triangulation, Refinement refinement,
                        AngleDefinition definition);

// The landmarks an angle depends on under a definition (the joint, its neighbours, and the palm
// points the anatomical definition measures against).
std::vector<int> landmarks_used(JointId joint, AngleDefinition definition);

std::vector<MeasuredAngle> angle_rows(const HandEstimate& hand, AngleDefinition definition,
                                 Handedness handedness, const std::string& subject);

// subject,hand,finger,joint,angle_deg,ci95_low,ci95_high,sd_views_deg,sd_shared_deg,method,views,
// qc,why (written atomically; qc is ok, wide or failed). Fields are quoted when they contain commas or quotes.
void write_angles_csv(const std::vector<MeasuredAngle>& rows, const std::filesystem::path& path);

}  // namespace hs
