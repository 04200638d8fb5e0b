#include "handsplatter/report/study_page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "handsplatter/core/error.h"
#include "handsplatter/report/html.h"
#include "handsplatter/stats/agreement_output.h"
#include "handsplatter/stats/bland_altman_plot.h"
#include "handsplatter/stats/csv.h"
#include "handsplatter/stats/interval_coverage.h"

namespace hs {

namespace {

namespace fs = std::filesystem;

std::vector<SweepRow> read_sweep(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open the sweep table", path.string());
  stats::CsvReader csv(in, path.string());
  stats::CsvRecord record;
  std::vector<SweepRow> rows;
  if (!csv.next(record) || record.fields.size() != 8) {
    throw Error("not a sweep table (expected 8 columns)", at_line(path, 1));
  }
  while (csv.next(record)) {
    if (record.fields.size() != 8) throw Error("expected 8 fields", at_line(path, record.line));
    try {
      rows.push_back({record.fields[0], record.fields[1], std::stoi(record.fields[2]),
                      std::stod(record.fields[3]), std::stod(record.fields[4]),
                      std::stod(record.fields[5]), record.fields[7] == "yes"});
    } catch (const std::exception&) {
      throw Error("a field is not a number", at_line(path, record.line));
    }
  }
  return rows;
}

std::string number(double v, int digits = 1) {
  if (!std::isfinite(v)) return "&ndash;";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

std::string limits(double lower, double upper) {
  if (!std::isfinite(lower) || !std::isfinite(upper)) return "&ndash;";
  return number(lower) + " to " + number(upper);
}

std::string with_interval(double v, const stats::Interval& ci) {
  if (!std::isfinite(v)) return "&ndash;";
  if (!std::isfinite(ci.lower)) return number(v);
  return number(v) + " <small>[" + number(ci.lower) + ", " + number(ci.upper) + "]</small>";
}

void agreement_section(std::ostringstream& out, const StudyPage& page) {
  const stats::AgreementReport& report = *page.agreement;
  const stats::RepeatedEstimator estimator = report.options.repeated;
  out << "<h2>Agreement with the reference</h2>\n<p>Reference: " << html_escape(page.reference)
      << "; " << report.matching.pairs.size()
      << " joints measured in both. Difference = HandSplatter &minus; reference, in degrees. "
         "The repeated-measures limits treat the joints of one hand as related (estimator <b>"
      << estimator_name(estimator) << "</b>: " << html_escape(estimator_citation(estimator))
      << "); they are the ones to quote. The independent-pairs limits are shown for "
         "comparison with studies that ignore the nesting.</p>\n";
  out << "<table><tr><th>group</th><th>joints</th><th>bias [95% CI]</th><th>95% limits "
         "(repeated measures) [95% CI]</th><th>95% limits (pairs independent)</th><th>MAE</th>"
         "<th>ICC(2,1)</th></tr>\n";
  for (std::size_t i = 0; i < report.groups.size(); ++i) {
    const stats::GroupResult& g = report.groups[i];
    if (g.grouping == stats::Grouping::kFingerJoint) continue;  // in the plots below
    const stats::RepeatedLimits& r = g.repeated;
    const bool rule = i > 0 && g.grouping != report.groups[i - 1].grouping;
    out << "<tr" << (rule ? " class=\"rule\"" : "") << "><td>" << html_escape(g.label)
        << "</td><td>" << g.pairs.size() << "</td><td>" << with_interval(r.bias, r.bias_ci)
        << "</td><td>" << limits(r.lower, r.upper);
    if (std::isfinite(r.lower_ci.lower)) {
      out << " <small>[" << number(r.lower_ci.lower) << ", " << number(r.lower_ci.upper)
          << "] / [" << number(r.upper_ci.lower) << ", " << number(r.upper_ci.upper)
          << "]</small>";
    }
    out << "</td><td>" << limits(g.loa.lower, g.loa.upper) << "</td><td>"
        << number(g.accuracy.mae) << "</td><td>" << number(g.icc.icc2, 3) << "</td></tr>\n";
  }
  out << "</table>\n";
  if (!report.matching.left_out.empty()) {
    out << "<p>" << report.matching.left_out.size()
        << " readings with a value were left out by their verdict (the study compares "
        << html_escape(page.include) << " readings; <code>handsplatter study --include ok,wide</code> "
           "compares the wide ones too).</p>\n";
  }
  const std::vector<stats::CoverageLevel> levels = stats::interval_coverage(report.matching);
  if (const std::string svg = stats::reliability_svg(levels); !svg.empty()) {
    const stats::CoverageLevel& l95 = levels.back();
    const std::span bytes(reinterpret_cast<const std::uint8_t*>(svg.data()), svg.size());
    out << "<h3>Do the intervals hold the reference?</h3>\n<p>The reference lies inside the 95% "
           "interval of " << l95.inside << " of " << l95.total << " readings ("
        << number(100.0 * l95.observed(), 0) << "%). An interval that means what it says holds "
           "it about as often as its level: the points lie on the dashed line; below it the "
           "intervals are too narrow, above it too wide.</p>\n<figure><img alt=\"reliability "
           "diagram\" src=\"data:image/svg+xml;base64," << base64_encode(bytes)
        << "\"><figcaption>Observed against nominal coverage (50, 80, 90, 95%)</figcaption></figure>\n";
  }
  out << "<h3>Bland&ndash;Altman plots</h3>\n<div class=\"plots\">\n";
  auto plot = [&](const stats::GroupResult& g) {
    const std::string svg =
        stats::bland_altman_svg(g, stats::PrintedCi::kExact, report.options.loa);
    const std::span bytes(reinterpret_cast<const std::uint8_t*>(svg.data()), svg.size());
    out << "<figure><img alt=\"Bland-Altman plot, " << html_escape(g.label)
        << "\" src=\"data:image/svg+xml;base64," << base64_encode(bytes) << "\"><figcaption>"
        << html_escape(g.label) << " (" << g.pairs.size() << " joints)</figcaption></figure>\n";
  };
  for (const stats::GroupResult& g : report.groups) {
    if (g.grouping != stats::Grouping::kFingerJoint) plot(g);
  }
  out << "</div>\n<details><summary>Per finger and joint</summary><div class=\"plots\">\n";
  for (const stats::GroupResult& g : report.groups) {
    if (g.grouping == stats::Grouping::kFingerJoint) plot(g);
  }
  out << "</div></details>\n";
}

void sweep_section(std::ostringstream& out, const std::vector<SweepRow>& rows) {
  out << "<h2>Hill-climbing sweep (the paper's Table I)</h2>\n<p>The paper's triangulation "
         "and angle definition, refined toward the hand cloud over a grid of radius (hand "
         "lengths) and iterations; the control has no refinement. Independent-pairs limits "
         "against the reference, in degrees.</p>\n<table><tr><th>radius</th><th>iterations</th>"
         "<th>joints</th><th>bias</th><th>lower limit</th><th>upper limit</th><th>range</th>"
         "</tr>\n";
  for (const SweepRow& r : rows) {
    out << "<tr" << (r.narrowest ? " class=\"best\"" : "") << "><td>" << html_escape(r.radius)
        << "</td><td>" << html_escape(r.iterations) << "</td><td>" << r.n << "</td><td>"
        << number(r.bias) << "</td><td>" << number(r.lower) << "</td><td>" << number(r.upper)
        << "</td><td>" << number(r.upper - r.lower) << (r.narrowest ? " (narrowest)" : "")
        << "</td></tr>\n";
  }
  out << "</table>\n";
}

void angles_section(std::ostringstream& out, const StudyPage& page) {
  using Column = std::pair<std::string, std::string>;  // finger, joint
  auto order = [](const Column& a, const Column& b) {
    return std::make_tuple(stats::finger_rank(a.first), a.first, stats::joint_rank(a.second),
                           a.second) < std::make_tuple(stats::finger_rank(b.first), b.first,
                                                       stats::joint_rank(b.second), b.second);
  };
  std::set<Column, decltype(order)> columns(order);
  std::map<std::pair<std::string, std::string>, std::map<Column, std::optional<double>>> cells;
  for (const stats::AngleRow& row : page.angles.rows) {
    columns.insert({row.key.finger, row.key.joint});
    cells[{row.key.subject, row.key.hand}][{row.key.finger, row.key.joint}] = row.angle_deg;
  }
  out << "<h2>Each hand's angles</h2>\n<p>Flexion in degrees (extension negative), the default "
         "method; &ndash; marks a joint the quality checks excluded (its report says why).</p>\n"
         "<div class=\"wide\"><table><tr><th>subject</th><th>hand</th>";
  for (const Column& c : columns) {
    out << "<th>" << html_escape(c.first) << "<br>" << html_escape(c.second) << "</th>";
  }
  out << "</tr>\n";
  for (std::size_t i = 0; i < page.hands.size(); ++i) {
    const study::StudyHand& h = page.hands[i];
    if (!page.outcomes[i].measured()) continue;
    const std::string link = (study::hand_workspace(h) / "report.html").generic_string();
    out << "<tr><td><a href=\"" << html_escape(link) << "\">" << html_escape(h.subject)
        << "</a></td><td>" << html_escape(h.hand) << "</td>";
    const auto found = cells.find({h.subject, h.hand});
    for (const Column& c : columns) {
      std::optional<double> v;
      if (found != cells.end()) {
        if (auto it = found->second.find(c); it != found->second.end()) v = it->second;
      }
      out << "<td>" << (v ? number(*v) : "&ndash;") << "</td>";
    }
    out << "</tr>\n";
  }
  out << "</table></div>\n";
}

}  // namespace

StudyPage load_study_page(const fs::path& out_dir) {
  StudyPage page;
  const study::WorkflowConfig config = study::read_workflow_config(out_dir / "workflow.json");
  page.hands = study::read_manifest(out_dir / config.manifest);
  for (const study::StudyHand& h : page.hands) {
    page.outcomes.push_back(
        study::read_outcome(out_dir / study::hand_workspace(h) / "outcome.json"));
  }
  page.angles = stats::read_angle_table(out_dir / "cohort/angles.csv");
  if (!config.reference.empty()) {
    page.reference = fs::path(config.reference).filename().string();
    stats::AgreementOptions options;
    options.groupings = {stats::Grouping::kFinger, stats::Grouping::kJoint,
                         stats::Grouping::kFingerJoint};
    options.repeated = stats::parse_estimator(config.estimator);
    page.include = config.include;
    stats::Matching matching =
        stats::match_tables(stats::read_angle_table(config.reference), page.angles,
                            stats::parse_included_verdicts(config.include, "workflow.json include"));
    page.left_out = matching.left_out.size();
    if (!matching.pairs.empty()) {
      page.agreement = stats::analyse_agreement(std::move(matching), options);
    }
    page.sweep = read_sweep(out_dir / "sweep/table1.csv");
  }
  return page;
}

std::string study_page_html(const StudyPage& page) {
  std::size_t measured = 0;
  for (const study::HandOutcome& o : page.outcomes) measured += o.measured();
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
         "<title>HandSplatter study</title><style>"
         "body{font-family:system-ui,sans-serif;margin:2em auto;max-width:72em;padding:0 1em;"
         "color:#222}table{border-collapse:collapse;margin:.5em 0}td,th{border-bottom:1px solid "
         "#ddd;padding:.25em .6em;text-align:right}td:first-child,th:first-child{text-align:left}"
         "tr.rule td{border-top:2px solid #888}tr.best{background:#eef6ee}.failed{color:#a00}"
         ".plots{display:flex;flex-wrap:wrap;gap:1em}figure{margin:0}figure img{width:22em}"
         ".wide{overflow-x:auto}small{color:#666}</style></head><body>\n";
  out << "<h1>HandSplatter study</h1>\n<p>" << page.hands.size() << " hands; " << measured
      << " measured";
  if (measured < page.hands.size()) {
    out << ", <span class=\"failed\">" << page.hands.size() - measured << " failed</span>";
  }
  out << ".</p>\n";
  if (measured < page.hands.size()) {
    out << "<h2>Hands that could not be measured</h2>\n<p>Their photos (or video) need a look: "
           "each error says what went wrong and where; each hand's full log is in "
           "<code>logs/measure/</code>.</p>\n<table><tr><th>subject</th><th>hand</th>"
           "<th style=\"text-align:left\">why</th></tr>\n";
    for (std::size_t i = 0; i < page.hands.size(); ++i) {
      if (page.outcomes[i].measured()) continue;
      out << "<tr class=\"failed\"><td>" << html_escape(page.hands[i].subject) << "</td><td>"
          << html_escape(page.hands[i].hand) << "</td><td style=\"text-align:left\">"
          << html_escape(page.outcomes[i].error) << "</td></tr>\n";
    }
    out << "</table>\n";
  }
  if (page.agreement) {
    agreement_section(out, page);
  } else if (!page.reference.empty() && page.left_out > 0) {
    out << "<h2>Agreement with the reference</h2>\n<p class=\"failed\">Nothing to compare: all "
        << page.left_out << " readings that match a joint of " << html_escape(page.reference)
        << " have a verdict outside " << html_escape(page.include)
        << " (their intervals are too wide for a clinical decision). <code>handsplatter study "
           "--include ok,wide</code> compares them as well.</p>\n";
  } else if (!page.reference.empty()) {
    out << "<h2>Agreement with the reference</h2>\n<p class=\"failed\">No joint of "
        << html_escape(page.reference) << " matches a measured joint.</p>\n";
  }
  if (!page.sweep.empty()) sweep_section(out, page.sweep);
  angles_section(out, page);
  out << "</body></html>\n";
  return out.str();
}

}  // namespace hs
