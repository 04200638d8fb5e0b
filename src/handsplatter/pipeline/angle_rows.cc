#include "handsplatter/pipeline/angle_rows.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "handsplatter/core/file_util.h"
#include "handsplatter/stats/csv.h"

namespace hs {

std::string method_name(Triangulation triangulation, Refinement refinement,
                        AngleDefinition definition) {
  return std::string(triangulation_name(triangulation)) + "+" +
         std::string(refinement_name(refinement)) + "+" +
         std::string(angle_definition_name(definition));
}

std::vector<int> landmarks_used(JointId joint, AngleDefinition definition) {
  const int j = landmark_of(joint).value();
  std::vector<int> used = {proximal_landmark(j), j, distal_landmark(j)};
  // The anatomical definition measures against the palm plane (wrist, index MCP, small MCP).
  if (definition == AngleDefinition::kAnatomical) used.insert(used.end(), {0, 5, 17});
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  return used;
}

std::vector<MeasuredAngle> angle_rows(const HandEstimate& hand, AngleDefinition definition,
                                 Handedness handedness, const std::string& subject) {
  HandLandmarks3 points;
  for (int l = 0; l < kNumLandmarks; ++l) points[l] = hand.points[l].position;
  std::vector<MeasuredAngle> rows;
  for (const JointId& joint : measured_joints()) {
    MeasuredAngle row;
    row.subject = subject;
    row.hand = handedness;
    row.joint = joint;
    row.method = method_name(hand.triangulation, hand.refinement, definition);
    std::string problems;
    int views = 1 << 30;
    for (int l : landmarks_used(joint, definition)) {
      const PointEstimate& p = hand.points[l];
      views = std::min(views, static_cast<int>(p.triangulated.views_used.size()));
      if (p.excluded) {
        if (!problems.empty()) problems += "; ";
        problems += std::string(landmark_name(l)) + ": " + p.qc;
      }
    }
    row.views = views;
    // A hand-level failure excludes every point for the same reason: say it once, not per point.
    if (!hand.failure.empty()) problems = hand.failure;
    const auto interval = hand.fit ? hand.fit->interval(joint, definition) : std::nullopt;
    if (interval) {
      row.ci95_low = interval->low_deg;
      row.ci95_high = interval->high_deg;
      row.sd_views_deg = interval->sd_views_deg;
      row.sd_shared_deg = interval->sd_shared_deg;
      if (interval->verdict == handfit::Verdict::kFailed && problems.empty()) problems = interval->why;
    }
    if (!problems.empty()) {
      row.why = problems;
      rows.push_back(std::move(row));
      continue;
    }
    row.angle_deg = joint_angle_deg(points, joint, definition, handedness);
    if (!row.angle_deg) {
      row.why = "degenerate geometry (points coincide)";
    } else if (!within_joint_limits(*row.angle_deg)) {
      std::ostringstream why;
      why << std::fixed << std::setprecision(0) << "angle of " << *row.angle_deg
          << " deg is beyond what a joint can do (" << kMostHyperextensionDeg << " to "
          << kMostFlexionDeg << "): the views' landmarks disagree";
      row.angle_deg.reset();
      row.why = why.str();
    } else {
      row.qc = interval ? interval->verdict : handfit::Verdict::kOk;
      if (interval) row.why = interval->why;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

using stats::csv_field;

void write_angles_csv(const std::vector<MeasuredAngle>& rows, const std::filesystem::path& path) {
  std::ostringstream out;
  out << "subject,hand,finger,joint,angle_deg,ci95_low,ci95_high,sd_views_deg,sd_shared_deg,method,"
         "views,qc,why\n";
  for (const auto& r : rows) {
    out << csv_field(r.subject) << ',' << handedness_name(r.hand) << ',' << finger_name(r.joint.finger)
        << ',' << joint_name(r.joint.joint) << ',';
    for (const auto& value : {r.angle_deg, r.ci95_low, r.ci95_high, r.sd_views_deg, r.sd_shared_deg}) {
      if (value) out << std::fixed << std::setprecision(2) << *value;
      out << ',';
    }
    out << csv_field(r.method) << ',' << r.views << ',' << handfit::verdict_name(r.qc) << ','
        << csv_field(r.why) << '\n';
  }
  write_text_atomic(path, out.str());
}

}  // namespace hs
