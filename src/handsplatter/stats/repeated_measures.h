// Limits of agreement when each subject contributes several pairs whose true value differs (here:
// the 14 joints of one hand), so the pairs of one subject are not independent.
//
//   RepeatedLimits r = repeated_limits_of_agreement(differences_by_subject);
//   RepeatedLimits z = repeated_limits_of_agreement(differences_by_subject, {},
//                                                   RepeatedEstimator::kZou2013);
//
// Input: differences (measured - reference) grouped by subject, any number per subject (>= 1).
// Two published estimators, which agree when every subject has as many pairs and differ on
// unbalanced data (a study whose QC excluded joints always is):
// kBlandAltman2007: Bland & Altman 2007 ("Agreement between methods of measurement with multiple
// observations per individual", J Biopharm Stat 17:571), true value varies: a one-way ANOVA of the
// differences by subject gives the within-subject variance MSW and the between-subject component
// (MSB - MSW) / lambda, lambda = (N^2 - sum m_i^2) / ((n - 1) N); the variance of a single
// difference is their sum; bias = mean of all N differences.
// Intervals: Zou 2013 ("Confidence interval estimation for the Bland-Altman limits of agreement
// with multiple observations per individual", Stat Methods Med Res 22:630), MOVER: the total
// variance MSB/lambda + (1 - 1/lambda) MSW gets its interval from the chi-square intervals of MSB
// (n - 1 df) and MSW (N - n df), and each limit combines that with the bias interval.
// The bias interval uses Var(mean) = s_b^2 sum m_i^2 / N^2 + MSW / N with t(n - 1).
// kZou2013: Zou 2013 (same paper as the intervals), true value varies: each subject counts once.
// Bias = the unweighted mean of the n subject means, its interval bias -/+ z s_dbar / sqrt(n)
// (normal quantile, as the paper and SimplyAgree's agree_nest); total variance
// s_dbar^2 + (1 - 1/m_h) s_w^2 with s_dbar^2 the variance of the subject means (n - 1 df), s_w^2
// the pooled within-subject variance (= MSW, N - n df) and m_h the harmonic mean of the m_i;
// MOVER on those two terms as above. `divisor` holds lambda or m_h, `between` the first term.
// Pure function; thread-safe. Fewer than 2 subjects: NaN spread and intervals.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "handsplatter/stats/limits_of_agreement.h"

namespace hs::stats {

enum class RepeatedEstimator { kBlandAltman2007, kZou2013 };

// "ba2007" / "zou2013" (the names the CLI and the outputs use), and the citation for a heading.
std::string estimator_name(RepeatedEstimator e);
std::string estimator_citation(RepeatedEstimator e);
// hs::UsageError on an unknown name.
RepeatedEstimator parse_estimator(const std::string& name);

struct RepeatedLimits {
  RepeatedEstimator estimator = RepeatedEstimator::kBlandAltman2007;
  std::size_t subjects = 0;
  std::size_t pairs = 0;
  double bias = std::numeric_limits<double>::quiet_NaN();
  double ms_within = std::numeric_limits<double>::quiet_NaN();   // residual mean square
  double ms_between = std::numeric_limits<double>::quiet_NaN();  // subjects mean square
  double divisor = std::numeric_limits<double>::quiet_NaN();     // lambda or m_h
  double between = std::numeric_limits<double>::quiet_NaN();     // MSB / lambda or s_dbar^2
  double sd = std::numeric_limits<double>::quiet_NaN();          // of one difference
  double lower = std::numeric_limits<double>::quiet_NaN();
  double upper = std::numeric_limits<double>::quiet_NaN();
  double z = 0.0;
  Interval bias_ci;
  Interval lower_ci, upper_ci;  // Zou 2013 MOVER
};

// Only `agreement`, `confidence` and `z` of the options apply.
RepeatedLimits repeated_limits_of_agreement(
    std::span<const std::vector<double>> by_subject, const LoaOptions& options = {},
    RepeatedEstimator estimator = RepeatedEstimator::kBlandAltman2007);

}  // namespace hs::stats
