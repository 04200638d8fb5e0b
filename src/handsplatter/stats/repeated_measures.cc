#include "handsplatter/stats/repeated_measures.h"

#include <algorithm>
#include <cmath>

#include "handsplatter/core/error.h"
#include "handsplatter/stats/distributions.h"

namespace hs::stats {

namespace {

// Relative distances of a chi-square variance estimate's interval ends from the estimate:
// df / chi2 - 1 above and 1 - df / chi2 below (the chi-square interval that MOVER recovers).
struct VarianceSpread {
  double down = 0.0;
  double up = 0.0;
};

VarianceSpread variance_spread(double df, double tail) {
  if (df <= 0.0) return {};  // the term has weight 0 (one pair per subject)
  return {1.0 - df / chi_squared_quantile(1.0 - tail, df),
          df / chi_squared_quantile(tail, df) - 1.0};
}

}  // namespace

std::string estimator_name(RepeatedEstimator e) {
  return e == RepeatedEstimator::kZou2013 ? "zou2013" : "ba2007";
}

std::string estimator_citation(RepeatedEstimator e) {
  return e == RepeatedEstimator::kZou2013
             ? "Zou 2013, every hand's mean weighted alike"
             : "Bland & Altman 2007, one-way ANOVA, every joint weighted alike";
}

RepeatedEstimator parse_estimator(const std::string& name) {
  if (name == "ba2007") return RepeatedEstimator::kBlandAltman2007;
  if (name == "zou2013") return RepeatedEstimator::kZou2013;
  throw UsageError("unknown repeated-measures estimator '" + name + "' (ba2007 or zou2013)",
                   "estimator");
}

RepeatedLimits repeated_limits_of_agreement(std::span<const std::vector<double>> by_subject,
                                            const LoaOptions& options,
                                            RepeatedEstimator estimator) {
  options.check();
  RepeatedLimits r;
  r.estimator = estimator;
  r.z = options.multiplier();
  const bool zou = estimator == RepeatedEstimator::kZou2013;
  double sum = 0.0;
  double sum_m2 = 0.0;
  double sum_inverse_m = 0.0;
  std::vector<double> means;
  for (const std::vector<double>& subject : by_subject) {
    if (subject.empty()) continue;
    ++r.subjects;
    r.pairs += subject.size();
    sum_m2 += static_cast<double>(subject.size() * subject.size());
    sum_inverse_m += 1.0 / static_cast<double>(subject.size());
    double subject_sum = 0.0;
    for (double d : subject) subject_sum += d;
    sum += subject_sum;
    means.push_back(subject_sum / static_cast<double>(subject.size()));
  }
  if (r.pairs == 0) return r;
  const double n_total = static_cast<double>(r.pairs);
  const double n = static_cast<double>(r.subjects);
  double mean_of_means = 0.0;
  for (double m : means) mean_of_means += m / n;
  const double grand_mean = sum / n_total;
  r.bias = zou ? mean_of_means : grand_mean;
  if (r.subjects < 2) return r;

  double ss_within = 0.0;
  double ss_between = 0.0;
  double ss_means = 0.0;
  std::size_t i = 0;
  for (const std::vector<double>& subject : by_subject) {
    if (subject.empty()) continue;
    const double subject_mean = means[i++];
    for (double d : subject) ss_within += (d - subject_mean) * (d - subject_mean);
    ss_between += static_cast<double>(subject.size()) * (subject_mean - grand_mean) *
                  (subject_mean - grand_mean);
    ss_means += (subject_mean - mean_of_means) * (subject_mean - mean_of_means);
  }
  const double df_within = n_total - n;
  const double df_between = n - 1.0;
  r.ms_within = df_within > 0.0 ? ss_within / df_within : 0.0;
  r.ms_between = ss_between / df_between;
  const double tail = (1.0 - options.confidence) / 2.0;
  double var_total = 0.0;
  if (zou) {
    r.divisor = n / sum_inverse_m;  // harmonic mean of the m_i
    r.between = ss_means / df_between;
    var_total = r.between + (1.0 - 1.0 / r.divisor) * r.ms_within;
    const double half = normal_quantile(1.0 - tail) * std::sqrt(r.between / n);
    r.bias_ci = {r.bias - half, r.bias + half};
  } else {
    r.divisor = (n_total * n_total - sum_m2) / (df_between * n_total);
    r.between = r.ms_between / r.divisor;
    // A negative between-subject component estimates 0 (Bland & Altman 2007).
    const double var_between = std::max(0.0, (r.ms_between - r.ms_within) / r.divisor);
    var_total = var_between + r.ms_within;
    const double se_bias =
        std::sqrt(var_between * sum_m2 / (n_total * n_total) + r.ms_within / n_total);
    const double t = students_t_quantile(1.0 - tail, df_between);
    r.bias_ci = {r.bias - t * se_bias, r.bias + t * se_bias};
  }
  r.sd = std::sqrt(var_total);
  r.lower = r.bias - r.z * r.sd;
  r.upper = r.bias + r.z * r.sd;

  // MOVER on the estimator between + (1 - 1/divisor) MSW: each term's chi-square interval,
  // combined in quadrature. Centred on the reported variance, which differs from the estimator
  // only when Bland & Altman's between-subject component was clipped at 0.
  const double within_term = (1.0 - 1.0 / r.divisor) * r.ms_within;
  const VarianceSpread b = variance_spread(df_between, tail);
  const VarianceSpread w = variance_spread(df_within, tail);
  const double var_low =
      std::max(0.0, var_total - std::hypot(r.between * b.down, within_term * w.down));
  const double var_high = var_total + std::hypot(r.between * b.up, within_term * w.up);
  const double sd_low = std::sqrt(var_low);
  const double sd_high = std::sqrt(var_high);

  const double bias_down = r.bias - r.bias_ci.lower;
  const double bias_up = r.bias_ci.upper - r.bias;
  r.upper_ci = {r.upper - std::hypot(bias_down, r.z * (r.sd - sd_low)),
                r.upper + std::hypot(bias_up, r.z * (sd_high - r.sd))};
  r.lower_ci = {r.lower - std::hypot(bias_down, r.z * (sd_high - r.sd)),
                r.lower + std::hypot(bias_up, r.z * (r.sd - sd_low))};
  return r;
}

}  // namespace hs::stats
