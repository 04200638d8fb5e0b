#include "handsplatter/stats/agreement_output.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "handsplatter/core/file_util.h"
#include "handsplatter/stats/interval_coverage.h"

namespace hs::stats {

namespace {

// "%.2f", or "-" for a statistic that could not be computed.
std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string text = buf;
  // A tiny negative that rounds to zero reads as "-0.00"; print it as zero.
  if (text.find_first_not_of("-0.") == std::string::npos && text[0] == '-') text.erase(0, 1);
  return text;
}

std::string plural(std::size_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

std::string with_ci(double v, const Interval& ci, int decimals) {
  if (!std::isfinite(v)) return "-";
  if (!std::isfinite(ci.lower) || !std::isfinite(ci.upper)) return fixed(v, decimals);
  return fixed(v, decimals) + " [" + fixed(ci.lower, decimals) + ", " + fixed(ci.upper, decimals) +
         "]";
}

std::string percent(double share) {
  return std::isfinite(share) ? fixed(100.0 * share, 1) + "%" : "-";
}

// Shortest text that reads back to the same double; empty for NaN (CSV convention).
std::string exact_text(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ptr);
}

// Columns padded to their widest cell: the first left-aligned, the others right-aligned; rule()
// draws a line of dashes across the table (under the header, between groupings).
class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header) {
    rows_.push_back(std::move(header));
    rule();
  }
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void rule() { rows_.emplace_back(); }
  std::string str() const {
    std::vector<std::size_t> width(rows_[0].size(), 0);
    for (const auto& row : rows_) {
      for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
    }
    std::size_t total = 0;
    for (std::size_t w : width) total += w + 2;
    std::string out;
    for (const auto& row : rows_) {
      if (row.empty()) {
        out += std::string(total - 2, '-') + "\n";
        continue;
      }
      std::string line;
      for (std::size_t c = 0; c < row.size(); ++c) {
        const std::string pad(width[c] - row[c].size(), ' ');
        line += c == 0 ? row[c] + pad : "  " + pad + row[c];
      }
      out += line + "\n";
    }
    return out;
  }

 private:
  std::vector<std::vector<std::string>> rows_;  // an empty row is a rule
};

const Interval& lower_ci(const LimitsOfAgreement& loa, PrintedCi ci) {
  return ci == PrintedCi::kExact ? loa.lower_exact : loa.lower_approx;
}
const Interval& upper_ci(const LimitsOfAgreement& loa, PrintedCi ci) {
  return ci == PrintedCi::kExact ? loa.upper_exact : loa.upper_approx;
}

std::string side_name(Side side) { return side == Side::kReference ? "reference" : "measured"; }

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
nlohmann::json interval(const Interval& i) { return {number(i.lower), number(i.upper)}; }

nlohmann::json row_json(const UnpairedRow& r) {
  nlohmann::json j = {{"side", side_name(r.side)},
                      {"line", r.row.line},
                      {"subject", r.row.key.subject},
                      {"finger", r.row.key.finger},
                      {"joint", r.row.key.joint}};
  if (!r.row.key.hand.empty()) j["hand"] = r.row.key.hand;
  return j;
}

}  // namespace

std::string describe_ci(PrintedCi ci, ApproxCi approx) {
  if (ci == PrintedCi::kExact) return "exact (Carkeet 2015, non-central t)";
  return approx == ApproxCi::kBlandAltman1999 ? "approximate (Bland & Altman 1999)"
                                              : "approximate (Bland & Altman 1986)";
}

std::string format_agreement_table(const AgreementReport& report, PrintedCi ci) {
  const LoaOptions& o = report.options.loa;
  const std::string conf = fixed(100.0 * o.confidence, 0) + "% CI";
  std::ostringstream out;
  const Matching& m = report.matching;
  out << "Agreement: difference = measured - reference, degrees\n";
  out << "Pairs: " << m.pairs.size() << " matched on subject, " << (m.by_hand ? "hand, " : "")
      << "finger, joint; " << plural(m.excluded.size(), "row") << " excluded (empty angle), "
      << plural(m.unmatched.size(), "row") << " without a partner\n";
  const double z = report.groups.empty() ? o.multiplier() : report.groups[0].loa.z;
  out << "Limits of agreement: " << fixed(100.0 * o.agreement, 0) << "% (bias -/+ " << fixed(z, 2)
      << " SD); their intervals: " << conf << ", " << describe_ci(ci, o.approx) << "\n\n";

  TextTable ba({"group", "n", "bias [" + conf + "]", "SD", "lower LoA [" + conf + "]",
                "upper LoA [" + conf + "]", "prop. bias slope [" + conf + "]"});
  TextTable rm({"group", "hands", "pairs", "bias [" + conf + "]", "SD",
                "lower LoA [" + conf + "]", "upper LoA [" + conf + "]"});
  TextTable err({"group", "n", "MAE", "RMSE", "|d|<=5", "|d|<=10", "ICC(2,1) [" + conf + "]",
                 "ICC(3,1) [" + conf + "]"});
  for (std::size_t i = 0; i < report.groups.size(); ++i) {
    const GroupResult& g = report.groups[i];
    if (i > 0 && g.grouping != report.groups[i - 1].grouping) {
      ba.rule();
      rm.rule();
      err.rule();
    }
    const std::string n = std::to_string(g.pairs.size());
    ba.add({g.label, n, with_ci(g.loa.bias, g.loa.bias_ci, 2), fixed(g.loa.sd, 2),
            with_ci(g.loa.lower, lower_ci(g.loa, ci), 2),
            with_ci(g.loa.upper, upper_ci(g.loa, ci), 2),
            with_ci(g.proportional.slope, g.proportional.slope_ci, 3)});
    const RepeatedLimits& r = g.repeated;
    rm.add({g.label, std::to_string(r.subjects), std::to_string(r.pairs),
            with_ci(r.bias, r.bias_ci, 2), fixed(r.sd, 2), with_ci(r.lower, r.lower_ci, 2),
            with_ci(r.upper, r.upper_ci, 2)});
    err.add({g.label, n, fixed(g.accuracy.mae, 2), fixed(g.accuracy.rmse, 2),
             percent(g.accuracy.within_5), percent(g.accuracy.within_10),
             with_ci(g.icc.icc2, g.icc.icc2_ci, 3), with_ci(g.icc.icc3, g.icc.icc3_ci, 3)});
  }
  out << "Bland-Altman, pairs taken as independent (slope: difference on mean, OLS)\n" << ba.str();
  out << "\nRepeated measures, several joints per hand (estimator " +
             estimator_name(report.options.repeated) + ": " +
             estimator_citation(report.options.repeated) + "; Zou 2013 MOVER intervals)\n"
      << rm.str();
  out << "\nError and reliability (ICC(2,1) absolute agreement, ICC(3,1) consistency; k = 2)\n"
      << err.str();

  constexpr std::size_t kListed = 20;
  // `with_verdict`: each row's qc beside it (why it was left out).
  auto list = [&](const std::string& title, const std::vector<UnpairedRow>& rows, bool with_verdict) {
    if (rows.empty()) return;
    out << "\n" << title << ":\n";
    for (std::size_t i = 0; i < rows.size() && i < kListed; ++i) {
      out << "  " << side_name(rows[i].side) << " line " << rows[i].row.line << ": "
          << rows[i].row.key.to_string() << (with_verdict ? " (" + rows[i].row.qc + ")" : "") << "\n";
    }
    if (rows.size() > kListed) out << "  ... and " << rows.size() - kListed << " more\n";
  };
  const std::vector<CoverageLevel> levels = interval_coverage(m);
  if (levels.back().total > 0) {
    out << "\nIntervals (the measured table's ci95_low, ci95_high): the reference inside the central";
    for (const CoverageLevel& l : levels) {
      out << " " << std::lround(100 * l.nominal) << "%: " << l.inside << " of " << l.total << " ("
          << std::lround(100 * l.observed()) << "%)" << (l.nominal < 0.95 ? "," : "\n");
    }
  }
  list("Excluded (empty angle_deg)", m.excluded, false);
  list(std::to_string(m.left_out.size()) +
           " readings with a value left out by their verdict (the qc column; --include chooses "
           "which verdicts count)",
       m.left_out, true);
  list("Without a partner in the other table", m.unmatched, false);
  return out.str();
}

void write_agreement_csv(std::ostream& out, const AgreementReport& report) {
  out << "grouping,group,n,bias,bias_ci_low,bias_ci_high,sd,loa_lower,loa_upper,"
         "loa_lower_exact_low,loa_lower_exact_high,loa_upper_exact_low,loa_upper_exact_high,"
         "loa_lower_approx_low,loa_lower_approx_high,loa_upper_approx_low,loa_upper_approx_high,"
         "rm_subjects,rm_bias,rm_sd,rm_loa_lower,rm_loa_lower_ci_low,rm_loa_lower_ci_high,"
         "rm_loa_upper,rm_loa_upper_ci_low,rm_loa_upper_ci_high,slope,slope_ci_low,slope_ci_high,"
         "mae,rmse,within_5,within_10,icc2_1,icc2_1_ci_low,icc2_1_ci_high,icc3_1,icc3_1_ci_low,"
         "icc3_1_ci_high,rm_estimator\n";
  for (const GroupResult& g : report.groups) {
    const LimitsOfAgreement& l = g.loa;
    const RepeatedLimits& r = g.repeated;
    // Labels are finger/joint names from the input; quote them in case they hold commas.
    std::string label;
    for (char c : g.label) label += c == '"' ? std::string("\"\"") : std::string(1, c);
    out << grouping_name(g.grouping) << ",\"" << label << "\"," << g.pairs.size();
    for (double v :
         {l.bias, l.bias_ci.lower, l.bias_ci.upper, l.sd, l.lower, l.upper, l.lower_exact.lower,
          l.lower_exact.upper, l.upper_exact.lower, l.upper_exact.upper, l.lower_approx.lower,
          l.lower_approx.upper, l.upper_approx.lower, l.upper_approx.upper}) {
      out << "," << exact_text(v);
    }
    out << "," << r.subjects;
    for (double v : {r.bias,
                     r.sd,
                     r.lower,
                     r.lower_ci.lower,
                     r.lower_ci.upper,
                     r.upper,
                     r.upper_ci.lower,
                     r.upper_ci.upper,
                     g.proportional.slope,
                     g.proportional.slope_ci.lower,
                     g.proportional.slope_ci.upper,
                     g.accuracy.mae,
                     g.accuracy.rmse,
                     g.accuracy.within_5,
                     g.accuracy.within_10,
                     g.icc.icc2,
                     g.icc.icc2_ci.lower,
                     g.icc.icc2_ci.upper,
                     g.icc.icc3,
                     g.icc.icc3_ci.lower,
                     g.icc.icc3_ci.upper}) {
      out << "," << exact_text(v);
    }
    out << "," << estimator_name(r.estimator) << "\n";
  }
}

void write_agreement_csv(const std::filesystem::path& path, const AgreementReport& report) {
  write_file_atomic(path, [&](std::ostream& out) { write_agreement_csv(out, report); });
}

nlohmann::json agreement_json(const AgreementReport& report, PrintedCi ci) {
  const LoaOptions& o = report.options.loa;
  nlohmann::json groups = nlohmann::json::array();
  for (const GroupResult& g : report.groups) {
    const LimitsOfAgreement& l = g.loa;
    const RepeatedLimits& r = g.repeated;
    groups.push_back({
        {"grouping", grouping_name(g.grouping)},
        {"group", g.label},
        {"n", g.pairs.size()},
        {"limits_of_agreement",
         {{"bias", number(l.bias)},
          {"bias_ci", interval(l.bias_ci)},
          {"sd", number(l.sd)},
          {"lower", number(l.lower)},
          {"upper", number(l.upper)},
          {"lower_ci_exact", interval(l.lower_exact)},
          {"upper_ci_exact", interval(l.upper_exact)},
          {"lower_ci_approx", interval(l.lower_approx)},
          {"upper_ci_approx", interval(l.upper_approx)}}},
        {"repeated_measures",
         {{"estimator", estimator_name(r.estimator)},
          {"subjects", r.subjects},
          {"pairs", r.pairs},
          {"bias", number(r.bias)},
          {"bias_ci", interval(r.bias_ci)},
          {"ms_within", number(r.ms_within)},
          {"ms_between", number(r.ms_between)},
          {"divisor", number(r.divisor)},
          {"between", number(r.between)},
          {"sd", number(r.sd)},
          {"lower", number(r.lower)},
          {"upper", number(r.upper)},
          {"lower_ci_mover", interval(r.lower_ci)},
          {"upper_ci_mover", interval(r.upper_ci)}}},
        {"proportional_bias",
         {{"slope", number(g.proportional.slope)},
          {"intercept", number(g.proportional.intercept)},
          {"slope_se", number(g.proportional.slope_se)},
          {"slope_ci", interval(g.proportional.slope_ci)}}},
        {"accuracy",
         {{"mae", number(g.accuracy.mae)},
          {"rmse", number(g.accuracy.rmse)},
          {"within_5", number(g.accuracy.within_5)},
          {"within_10", number(g.accuracy.within_10)}}},
        {"icc",
         {{"icc2_1", number(g.icc.icc2)},
          {"icc2_1_ci", interval(g.icc.icc2_ci)},
          {"icc3_1", number(g.icc.icc3)},
          {"icc3_1_ci", interval(g.icc.icc3_ci)}}},
    });
  }
  nlohmann::json excluded = nlohmann::json::array();
  for (const UnpairedRow& r : report.matching.excluded) excluded.push_back(row_json(r));
  nlohmann::json unmatched = nlohmann::json::array();
  for (const UnpairedRow& r : report.matching.unmatched) unmatched.push_back(row_json(r));
  // Every pair with the lines it came from, so a reader can redo any statistic or plot.
  nlohmann::json matched = nlohmann::json::array();
  for (const MatchedPair& p : report.matching.pairs) {
    nlohmann::json j = {{"subject", p.key.subject},
                        {"finger", p.key.finger},
                        {"joint", p.key.joint},
                        {"reference", p.reference},
                        {"measured", p.measured},
                        {"difference", p.difference()},
                        {"reference_line", p.reference_line},
                        {"measured_line", p.measured_line}};
    if (!p.key.hand.empty()) j["hand"] = p.key.hand;
    matched.push_back(std::move(j));
  }
  return {
      {"difference", "measured - reference"},
      {"unit", "deg"},
      {"agreement_level", o.agreement},
      {"confidence_level", o.confidence},
      {"sd_multiplier", o.multiplier()},
      {"printed_ci", describe_ci(ci, o.approx)},
      {"repeated_estimator", estimator_name(report.options.repeated)},
      {"repeated_estimator_citation", estimator_citation(report.options.repeated)},
      {"matched_by_hand", report.matching.by_hand},
      {"pairs", report.matching.pairs.size()},
      {"matched", matched},
      {"excluded", excluded},
      {"unmatched", unmatched},
      {"groups", groups},
  };
}

void write_agreement_json(const std::filesystem::path& path, const AgreementReport& report,
                          PrintedCi ci) {
  write_text_atomic(path, agreement_json(report, ci).dump(2) + "\n");
}

}  // namespace hs::stats
