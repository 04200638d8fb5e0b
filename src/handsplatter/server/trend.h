// A patient's progress, the reason a clinic keeps records: per joint, the angle at every visit
// with its 95% interval as an SVG plot that reads on a phone, the change between the last two
// visits with a plain verdict, and the visits as a CSV in the angle-table shape that
// `handsplatter agreement` and `study` read (stats/angle_table.h).
//
// The verdict: two readings a and b with 95% intervals, each read as a normal with SD
// (high - low) / (2 x 1.96); the change b - a has SD sqrt(sd_a^2 + sd_b^2), and it is "larger
// than the measurements' uncertainty" when it lies outside +-1.96 of those SDs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "handsplatter/server/store.h"

namespace hs::server {

struct VisitAngles {
  Visit visit;
  std::vector<VisitAngle> angles;
};

struct JointChange {
  std::string finger, joint;
  std::optional<double> before_deg, after_deg, change_deg, uncertainty_deg;  // uncertainty: the 95% half-width
  std::string before_qc, after_qc;  // each reading's verdict (ok, wide, failed; empty: no reading)
  std::string verdict;  // "changed", "within uncertainty", or "not measured at both visits"
};

// The 14 joints in goniometry's order, each finger's joints proximal to distal.
std::vector<std::pair<std::string, std::string>> trend_joints();

std::vector<JointChange> change_between(const VisitAngles& before, const VisitAngles& after);

// A small SVG plot per joint in a <div class="trends"> (the page's grid lays them out: a finger
// a row, two plots a row on a phone), the visits along x in date order, one y scale for all;
// every text escaped.
std::string trend_svg(const std::vector<VisitAngles>& visits);

// The rows of angles.csv for the visits: subject (the patient's clinic id, or for a study the
// clinic id and the visit's date), hand, finger, joint, angle_deg, ci95_low, ci95_high, qc,
// visit, date, pose.
std::string angles_csv(const std::vector<std::pair<Patient, VisitAngles>>& rows, bool subject_per_visit);

}  // namespace hs::server
