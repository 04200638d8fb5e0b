#include "handsplatter/stats/repeated_measures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include "handsplatter/core/error.h"
#include "handsplatter/stats/distributions.h"

namespace hs::stats {
namespace {

// Bland & Altman 2007 (J Biopharm Stat 17:571-582), Table 1, after Bland & Altman 1999 (Stat
// Methods Med Res 8:135): cardiac ejection fraction (%) of 12 subjects by radionuclide
// ventriculography (RV) and impedance cardiography (IC), 1-6 simultaneous pairs per subject
// (60 pairs). Rows: subject, RV, IC.
struct Pair {
  int subject;
  double rv;
  double ic;
};
const std::vector<Pair> kEjection = {
    {1, 7.83, 6.57},  {1, 7.42, 5.62},  {1, 7.89, 6.90},  {1, 7.12, 6.57},  {1, 7.88, 6.35},
    {2, 6.16, 4.06},  {2, 7.26, 4.29},  {2, 6.71, 4.26},  {2, 6.54, 4.09},  {3, 4.75, 4.71},
    {3, 5.24, 5.50},  {3, 4.86, 5.08},  {3, 4.78, 5.02},  {3, 6.05, 6.01},  {3, 5.42, 5.67},
    {4, 4.21, 4.14},  {4, 3.61, 4.20},  {4, 3.72, 4.61},  {4, 3.87, 4.68},  {4, 3.92, 5.04},
    {5, 3.13, 3.03},  {5, 2.98, 2.86},  {5, 2.85, 2.77},  {5, 3.17, 2.46},  {5, 3.09, 2.32},
    {5, 3.12, 2.43},  {6, 5.92, 5.90},  {6, 6.42, 5.81},  {6, 5.92, 5.70},  {6, 6.27, 5.76},
    {7, 7.13, 5.09},  {7, 6.62, 4.63},  {7, 6.58, 4.61},  {7, 6.93, 5.09},  {8, 4.54, 4.72},
    {8, 4.81, 4.61},  {8, 5.11, 4.36},  {8, 5.29, 4.20},  {8, 5.39, 4.36},  {8, 5.57, 4.20},
    {9, 4.48, 3.17},  {9, 4.92, 3.12},  {9, 3.97, 2.96},  {10, 4.22, 4.35}, {10, 4.65, 4.62},
    {10, 4.74, 3.16}, {10, 4.44, 3.53}, {10, 4.50, 3.53}, {11, 6.78, 7.20}, {11, 6.07, 6.09},
    {11, 6.52, 7.00}, {11, 6.42, 7.10}, {11, 6.41, 7.40}, {11, 5.76, 6.80}, {12, 5.06, 4.50},
    {12, 4.72, 4.20}, {12, 4.90, 3.80}, {12, 4.80, 3.80}, {12, 4.90, 4.20}, {12, 5.10, 4.50},
};

std::vector<std::vector<double>> ejection_by_subject() {
  std::map<int, std::vector<double>> grouped;
  for (const Pair& p : kEjection) grouped[p.subject].push_back(p.rv - p.ic);
  std::vector<std::vector<double>> out;
  for (auto& [subject, d] : grouped) out.push_back(std::move(d));
  return out;
}

// The paper's "true value varies" analysis: one-way ANOVA of RV - IC by subject (residual mean
// square 0.1707, subjects mean square 4.2091), divisor 4.98, variance of a difference 0.9813,
// SD 0.99, limits 0.60 -/+ 1.96 x 0.99 = -1.34 to 2.54. Tolerances are half the last printed digit.
TEST(RepeatedMeasures, ReproducesTheBlandAltman2007EjectionFractionExample) {
  const auto by_subject = ejection_by_subject();
  LoaOptions options;
  options.z = 1.96;
  const RepeatedLimits r = repeated_limits_of_agreement(by_subject, options);
  ASSERT_EQ(r.subjects, 12u);
  ASSERT_EQ(r.pairs, 60u);
  EXPECT_NEAR(r.ms_within, 0.1707, 5e-5);
  EXPECT_NEAR(r.ms_between, 4.2091, 5e-5);
  EXPECT_NEAR(r.divisor, 4.98, 5e-3);
  EXPECT_NEAR(r.sd * r.sd, 0.9813, 5e-5);
  EXPECT_NEAR(r.sd, 0.99, 5e-3);
  EXPECT_NEAR(r.bias, 0.60, 5e-3);
  EXPECT_NEAR(r.lower, -1.34, 5e-3);
  EXPECT_NEAR(r.upper, 2.54, 5e-3);
  // MOVER intervals lie around their limits and are wider outwards (the SD's chi-square
  // interval is skewed up).
  EXPECT_LT(r.upper_ci.lower, r.upper);
  EXPECT_GT(r.upper_ci.upper, r.upper);
  EXPECT_GT(r.upper_ci.upper - r.upper, r.upper - r.upper_ci.lower);
  EXPECT_GT(r.lower - r.lower_ci.lower, r.lower_ci.upper - r.lower);
}

// SimplyAgree's `reps` data set, quoted from the R package's data/reps.csv (CRAN mirror
// https://github.com/cran/SimplyAgree, data/reps.csv; columns id, x, y; NA written as NaN here).
// The package documents it (R/data.R) as "A fake data set of a agreement study where both
// measures have replicates"; its vignettes call it data "from the Zou 2013 paper". Its values are
// the first four subjects of kEjection above with two y values blanked. Like SimplyAgree (drop_na)
// we drop incomplete rows: 18 pairs, m_i = 4, 3, 6, 5.
struct RepsRow {
  int id;
  double x;
  double y;
};
constexpr double kNA = std::numeric_limits<double>::quiet_NaN();
const std::vector<RepsRow> kReps = {
    {1, 7.83, 6.57}, {1, 7.42, 5.62}, {1, 7.89, 6.9},  {1, 7.12, 6.57}, {1, 7.88, kNA},
    {2, 6.16, 4.06}, {2, 7.26, 4.29}, {2, 6.71, 4.26}, {2, 6.54, kNA},  {3, 4.75, 4.71},
    {3, 5.24, 5.5},  {3, 4.86, 5.08}, {3, 4.78, 5.02}, {3, 6.05, 6.01}, {3, 5.42, 5.67},
    {4, 4.21, 4.14}, {4, 3.61, 4.2},  {4, 3.72, 4.61}, {4, 3.87, 4.68}, {4, 3.92, 5.04},
};

// What SimplyAgree prints for `reps` and what of it we reproduce.
//
// Published figures (SimplyAgree vignette "Agreement Tests",
// https://aaroncaldwell.us/SimplyAgree/articles/agree_tests.html, source articles/agree_tests.md
// in github.com/arcaldwell49/SimplyAgree):
//   agree_test(x = reps$x, y = reps$y, agree.level = .8): Bias 0.4383 (the plain mean of the 18
//     complete-pair differences; also printed by agreement_limit(data = reps, x = "x", y = "y")
//     in the "Agreement & Tolerance Limits" vignette).
//   agree_nest(x = "x", y = "y", id = "id", data = reps, agree.level = .8), "Nested Data Points
//     (true value may vary)", defaults conf.level = .95, TOST = TRUE:
//       Bias      0.7101 [-0.6824, 2.1026]  (CI level 0.95)
//       Lower LoA -1.1626 [-4.8172, 0.1811] (CI level 0.90: TOST makes each LoA CI one-sided 95%)
//       Upper LoA  2.5828 [1.2390, 6.2374]  (CI level 0.90)
// These are 80% limits, not 95%. The 95% "nest" figures in the other vignette
// (agreement_limit(..., data_type = "nest", loa_calc = "mover", agree.level = .95): Bias 0.7046,
// LoA -2.153 / 3.562, SD 1.4581) come from an lme4 REML fit and one-sided outer CIs, which no
// closed form here reproduces, so they are not tested.
//
// agree_nest (R/agree_nest.R) implements Zou 2013's "true value varies" estimator, which
// RepeatedEstimator::kZou2013 is: the published figures are expected of it directly. agree_nest's
// TOST default makes each LoA interval one-sided 95%, i.e. our two-sided 90% interval; its bias
// interval is two-sided 95%. Bland & Altman 2007's estimator (the default) weights every pair
// instead of every subject, and on these unbalanced data gives the plain mean, 0.4383. Zou's
// paper's own example table was not reachable; none of its numbers are used. Tolerances: half a
// unit of the last printed digit (5e-5).
std::vector<std::vector<double>> reps_by_subject() {
  std::map<int, std::vector<double>> grouped;
  for (const RepsRow& row : kReps) {
    if (std::isnan(row.x) || std::isnan(row.y)) continue;
    grouped[row.id].push_back(row.x - row.y);
  }
  std::vector<std::vector<double>> by_subject;
  for (auto& [id, d] : grouped) by_subject.push_back(std::move(d));
  return by_subject;
}

TEST(RepeatedMeasures, Zou2013ReproducesSimplyAgreeAgreeNestOnReps) {
  const auto by_subject = reps_by_subject();
  LoaOptions options;
  options.agreement = 0.8;
  const RepeatedLimits r =
      repeated_limits_of_agreement(by_subject, options, RepeatedEstimator::kZou2013);
  ASSERT_EQ(r.subjects, 4u);
  ASSERT_EQ(r.pairs, 18u);
  EXPECT_EQ(r.estimator, RepeatedEstimator::kZou2013);
  EXPECT_NEAR(r.divisor, 4.0 / (1.0 / 4 + 1.0 / 3 + 1.0 / 6 + 1.0 / 5), 1e-12);
  EXPECT_NEAR(r.bias, 0.7101, 5e-5);
  EXPECT_NEAR(r.bias_ci.lower, -0.6824, 5e-5);
  EXPECT_NEAR(r.bias_ci.upper, 2.1026, 5e-5);
  EXPECT_NEAR(r.lower, -1.1626, 5e-5);
  EXPECT_NEAR(r.upper, 2.5828, 5e-5);

  options.confidence = 0.90;  // each LoA bound one-sided 95%, as TOST
  const RepeatedLimits tost =
      repeated_limits_of_agreement(by_subject, options, RepeatedEstimator::kZou2013);
  EXPECT_NEAR(tost.lower_ci.lower, -4.8172, 5e-5);
  EXPECT_NEAR(tost.lower_ci.upper, 0.1811, 5e-5);
  EXPECT_NEAR(tost.upper_ci.lower, 1.2390, 5e-5);
  EXPECT_NEAR(tost.upper_ci.upper, 6.2374, 5e-5);

  const RepeatedLimits ba = repeated_limits_of_agreement(by_subject, options);
  EXPECT_NEAR(ba.bias, 0.4383, 5e-5);  // agree_test / agreement_limit (simple): Bias 0.4383
  EXPECT_DOUBLE_EQ(ba.ms_within, r.ms_within);  // Zou's s_w^2 is the ANOVA's residual
}

// With as many pairs per subject the two estimators are one: lambda = m_h = m, the mean of the
// means is the grand mean, and MSB / m is the variance of the subject means. Only the bias
// interval's quantile differs: t(n - 1) for Bland & Altman, normal for Zou, on the same SE.
TEST(RepeatedMeasures, EstimatorsAgreeOnBalancedData) {
  const std::vector<std::vector<double>> balanced = {
      {1.0, 2.5, 0.5}, {3.0, 2.0, 4.5}, {-1.0, 0.0, 0.5}, {2.0, 2.0, 3.5}, {0.0, 1.5, -0.5}};
  const RepeatedLimits ba = repeated_limits_of_agreement(balanced);
  const RepeatedLimits zou =
      repeated_limits_of_agreement(balanced, {}, RepeatedEstimator::kZou2013);
  EXPECT_NEAR(ba.divisor, 3.0, 1e-12);
  EXPECT_NEAR(zou.divisor, 3.0, 1e-12);
  EXPECT_NEAR(ba.bias, zou.bias, 1e-12);
  EXPECT_NEAR(ba.between, zou.between, 1e-12);
  EXPECT_NEAR(ba.sd, zou.sd, 1e-12);
  EXPECT_NEAR((ba.bias_ci.upper - ba.bias) / students_t_quantile(0.975, 4.0),
              (zou.bias_ci.upper - zou.bias) / normal_quantile(0.975), 1e-12);
}

TEST(RepeatedMeasures, EstimatorNamesRoundTrip) {
  for (RepeatedEstimator e : {RepeatedEstimator::kBlandAltman2007, RepeatedEstimator::kZou2013}) {
    EXPECT_EQ(parse_estimator(estimator_name(e)), e);
  }
  EXPECT_THROW(parse_estimator("zou"), UsageError);
}

// With one pair per subject the ANOVA degenerates (lambda = 1, no within-subject term) and the
// MOVER interval must become Donner & Zou's single-sample one, written out here directly from the
// SD's chi-square interval and the t interval of the mean.
TEST(RepeatedMeasures, OnePairPerSubjectReducesToTheSingleSampleMover) {
  const std::vector<double> d = {1.2, -0.4, 2.5, 0.3, 1.9, -1.1, 0.8, 3.0, 0.0, 1.4};
  std::vector<std::vector<double>> by_subject;
  for (double v : d) by_subject.push_back({v});
  const RepeatedLimits r = repeated_limits_of_agreement(by_subject);
  const LimitsOfAgreement simple = limits_of_agreement(d);
  EXPECT_NEAR(r.divisor, 1.0, 1e-12);
  EXPECT_NEAR(r.sd, simple.sd, 1e-12);
  EXPECT_NEAR(r.bias_ci.lower, simple.bias_ci.lower, 1e-12);
  const double n = 10.0;
  const double sd_high = simple.sd * std::sqrt((n - 1) / chi_squared_quantile(0.025, n - 1));
  const double sd_low = simple.sd * std::sqrt((n - 1) / chi_squared_quantile(0.975, n - 1));
  const double half = simple.bias_ci.upper - simple.bias;
  EXPECT_NEAR(r.upper_ci.upper, simple.upper + std::hypot(half, simple.z * (sd_high - simple.sd)),
              1e-12);
  EXPECT_NEAR(r.upper_ci.lower, simple.upper - std::hypot(half, simple.z * (simple.sd - sd_low)),
              1e-12);
}

// Coverage by simulation (fixed seed), the check Zou 2013 makes of MOVER: 15 subjects with 2-6
// pairs each, between-subject SD 3 and within-subject SD 2. MOVER is approximate; Zou reports
// coverage close to nominal for such designs. 2000 draws: binomial SE 0.005, band 0.95 -/+ 0.02.
class MoverCoverage : public ::testing::TestWithParam<RepeatedEstimator> {};

TEST_P(MoverCoverage, IntervalCoversTheTrueLimit) {
  std::mt19937 rng(2013);
  std::normal_distribution<double> between(1.0, 3.0);
  std::normal_distribution<double> within(0.0, 2.0);
  std::uniform_int_distribution<int> pairs(2, 6);
  const double true_upper = 1.0 + 1.959963985 * std::sqrt(9.0 + 4.0);
  const double true_lower = 1.0 - 1.959963985 * std::sqrt(9.0 + 4.0);
  int upper_hits = 0;
  int lower_hits = 0;
  const int trials = 2000;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<std::vector<double>> by_subject(15);
    for (auto& subject : by_subject) {
      const double offset = between(rng);
      const int m = pairs(rng);
      for (int j = 0; j < m; ++j) subject.push_back(offset + within(rng));
    }
    const RepeatedLimits r = repeated_limits_of_agreement(by_subject, {}, GetParam());
    upper_hits += r.upper_ci.lower <= true_upper && true_upper <= r.upper_ci.upper;
    lower_hits += r.lower_ci.lower <= true_lower && true_lower <= r.lower_ci.upper;
  }
  EXPECT_NEAR(upper_hits / static_cast<double>(trials), 0.95, 0.02);
  EXPECT_NEAR(lower_hits / static_cast<double>(trials), 0.95, 0.02);
}

INSTANTIATE_TEST_SUITE_P(BothEstimators, MoverCoverage,
                         ::testing::Values(RepeatedEstimator::kBlandAltman2007,
                                           RepeatedEstimator::kZou2013));

TEST(RepeatedMeasures, OneSubjectHasNoSpread) {
  const std::vector<std::vector<double>> one = {{1.0, 2.0, 3.0}};
  const RepeatedLimits r = repeated_limits_of_agreement(one);
  EXPECT_EQ(r.subjects, 1u);
  EXPECT_DOUBLE_EQ(r.bias, 2.0);
  EXPECT_TRUE(std::isnan(r.sd));
}

}  // namespace
}  // namespace hs::stats
