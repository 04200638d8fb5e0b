#include "handsplatter/server/trend.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "handsplatter/goniometry/hand_model.h"
#include "handsplatter/report/html.h"
#include "handsplatter/stats/csv.h"

namespace hs::server {

namespace {

constexpr double kZ95 = 1.959963984540054;

std::string number(double v, int decimals = 1) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string optional_number(const std::optional<double>& v, int decimals) {
  return v ? number(*v, decimals) : std::string();
}

const VisitAngle* find(const VisitAngles& v, const std::string& finger, const std::string& joint) {
  for (const VisitAngle& a : v.angles) {
    if (a.finger == finger && a.joint == joint) return &a;
  }
  return nullptr;
}

std::optional<double> sd_of(const VisitAngle& a) {
  if (!a.ci95_low || !a.ci95_high) return std::nullopt;
  return (*a.ci95_high - *a.ci95_low) / (2 * kZ95);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> trend_joints() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const JointId& j : measured_joints()) out.emplace_back(finger_name(j.finger), joint_name(j.joint));
  return out;
}

std::vector<JointChange> change_between(const VisitAngles& before, const VisitAngles& after) {
  std::vector<JointChange> out;
  for (const auto& [finger, joint] : trend_joints()) {
    JointChange c{finger, joint, {}, {}, {}, {}, {}, {}, "not measured at both visits"};
    const VisitAngle* a = find(before, finger, joint);
    const VisitAngle* b = find(after, finger, joint);
    if (a != nullptr) {
      c.before_deg = a->angle_deg;
      c.before_qc = a->qc;
    }
    if (b != nullptr) {
      c.after_deg = b->angle_deg;
      c.after_qc = b->qc;
    }
    if (a != nullptr && b != nullptr && a->angle_deg && b->angle_deg) {
      c.change_deg = *b->angle_deg - *a->angle_deg;
      const auto sa = sd_of(*a);
      const auto sb = sd_of(*b);
      if (sa && sb) {
        c.uncertainty_deg = kZ95 * std::hypot(*sa, *sb);
        c.verdict = std::abs(*c.change_deg) > *c.uncertainty_deg ? "changed" : "within uncertainty";
      } else {
        c.verdict = "no interval at one visit";
      }
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::string trend_svg(const std::vector<VisitAngles>& visits) {
  // One small plot a joint, laid out by the page (a finger a row on a desk, two a row on a phone).
  constexpr int kPanelW = 200, kPanelH = 130, kLeft = 34, kTop = 22, kPlotW = 156, kPlotH = 80;
  double lo = -10, hi = 100;
  for (const VisitAngles& v : visits) {
    for (const VisitAngle& a : v.angles) {
      for (const auto& x : {a.angle_deg, a.ci95_low, a.ci95_high}) {
        if (x) {
          lo = std::min(lo, std::floor(*x / 10) * 10);
          hi = std::max(hi, std::ceil(*x / 10) * 10);
        }
      }
    }
  }
  const int n = static_cast<int>(visits.size());
  auto x_of = [&](int i) { return kLeft + (n <= 1 ? kPlotW / 2.0 : kPlotW * i / (n - 1.0)); };
  auto y_of = [&](double deg) { return kTop + kPlotH * (hi - deg) / (hi - lo); };
  std::string out = "<div class=\"trends\">\n";
  for (const auto& [finger, joint] : trend_joints()) {
    std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"trend\" viewBox=\"0 0 " +
                      std::to_string(kPanelW) + " " + std::to_string(kPanelH) + "\" role=\"img\" aria-label=\"" +
                      html_escape(finger + " " + joint) + " at every visit\">";
    svg += "<text x=\"" + std::to_string(kLeft) + "\" y=\"14\" class=\"panel\">" + html_escape(finger + " " + joint) +
           "</text>";
    svg += "<rect x=\"" + std::to_string(kLeft) + "\" y=\"" + std::to_string(kTop) + "\" width=\"" +
           std::to_string(kPlotW) + "\" height=\"" + std::to_string(kPlotH) + "\" class=\"frame\"/>";
    for (double tick : {lo, 0.0, hi}) {
      svg += "<text x=\"" + std::to_string(kLeft - 4) + "\" y=\"" + number(y_of(tick) + 4) + "\" class=\"tick\">" +
             number(tick, 0) + "</text>";
      svg += "<line x1=\"" + std::to_string(kLeft) + "\" x2=\"" + std::to_string(kLeft + kPlotW) + "\" y1=\"" +
             number(y_of(tick)) + "\" y2=\"" + number(y_of(tick)) + "\" class=\"grid\"/>";
    }
    std::string path;
    for (int i = 0; i < n; ++i) {
      const VisitAngles& v = visits[static_cast<std::size_t>(i)];
      const VisitAngle* a = find(v, finger, joint);
      const std::string x = number(x_of(i));
      if (a != nullptr && a->ci95_low && a->ci95_high) {
        svg += "<line x1=\"" + x + "\" x2=\"" + x + "\" y1=\"" + number(y_of(*a->ci95_low)) + "\" y2=\"" +
               number(y_of(*a->ci95_high)) + "\" class=\"interval\"/>";
      }
      if (a != nullptr && a->angle_deg) {
        svg += "<circle cx=\"" + x + "\" cy=\"" + number(y_of(*a->angle_deg)) + "\" r=\"3.5\" class=\"angle\"><title>" +
               html_escape(v.visit.date + ": " + number(*a->angle_deg) + " deg") + "</title></circle>";
        path += (path.empty() ? "M" : " L") + x + "," + number(y_of(*a->angle_deg));
      }
    }
    if (!path.empty()) svg += "<path d=\"" + path + "\" class=\"line\"/>";
    if (n > 0) {
      svg += "<text x=\"" + std::to_string(kLeft) + "\" y=\"" + std::to_string(kTop + kPlotH + 16) + "\" class=\"date\">" +
             html_escape(visits.front().visit.date) + "</text>";
    }
    if (n > 1) {
      svg += "<text x=\"" + std::to_string(kLeft + kPlotW) + "\" y=\"" + std::to_string(kTop + kPlotH + 16) +
             "\" class=\"date end\">" + html_escape(visits.back().visit.date) + "</text>";
    }
    out += svg + "</svg>\n";
    // The thumb has no DIP: an empty cell keeps each finger on its own row of three.
    if (finger == "thumb" && joint == "IP") out += "<div class=\"trend-gap\" aria-hidden=\"true\"></div>\n";
  }
  return out + "</div>\n";
}

std::string angles_csv(const std::vector<std::pair<Patient, VisitAngles>>& rows, bool subject_per_visit) {
  std::string out = "subject,hand,finger,joint,angle_deg,ci95_low,ci95_high,qc,visit,date,pose\n";
  for (const auto& [patient, v] : rows) {
    const std::string subject = subject_per_visit ? patient.clinic_id + "_" + v.visit.date : patient.clinic_id;
    for (const VisitAngle& a : v.angles) {
      out += stats::csv_field(subject) + "," + v.visit.side + "," + a.finger + "," + a.joint + "," +
             optional_number(a.angle_deg, 2) + "," + optional_number(a.ci95_low, 2) + "," +
             optional_number(a.ci95_high, 2) + "," + stats::csv_field(a.qc) + "," + std::to_string(v.visit.id) + "," +
             v.visit.date + "," + stats::csv_field(v.visit.pose) + "\n";
    }
  }
  return out;
}

}  // namespace hs::server
