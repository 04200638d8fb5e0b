// The whole agreement analysis of a matched reference/measured angle table: every statistic of
// the issue for all pairs and for each requested grouping (per finger, per joint, per finger x
// joint), in a fixed order (all; fingers radial to ulnar; joints proximal to distal; unknown names
// after the known ones, alphabetically).
//
//   AgreementReport r = analyse_agreement(match_tables(ref, meas), options);
//
// Differences are measured - reference, in degrees. The repeated-measures limits treat the pairs
// of one hand as correlated (several joints per hand, true value varies), by either published
// estimator (AgreementOptions::repeated). ICCs treat each
// pair as one target rated by k = 2 raters (reference, measured). A future `sweep` computes one
// Table I row per setting with limits_of_agreement(differences) directly.
// Pure function; thread-safe.
#pragma once

#include <string>
#include <vector>

#include "handsplatter/stats/accuracy.h"
#include "handsplatter/stats/angle_table.h"
#include "handsplatter/stats/icc.h"
#include "handsplatter/stats/limits_of_agreement.h"
#include "handsplatter/stats/regression.h"
#include "handsplatter/stats/repeated_measures.h"

namespace hs::stats {

enum class Grouping { kAll, kFinger, kJoint, kFingerJoint };

std::string grouping_name(Grouping g);  // "all", "finger", "joint", "finger-joint"
// Parses the CLI's comma list ("finger,joint"); hs::UsageError on an unknown name.
std::vector<Grouping> parse_groupings(const std::string& list);

struct AgreementOptions {
  LoaOptions loa;
  RepeatedEstimator repeated = RepeatedEstimator::kBlandAltman2007;
  std::vector<Grouping> groupings = {Grouping::kFinger, Grouping::kJoint};
  void check() const;
};

struct GroupResult {
  Grouping grouping = Grouping::kAll;
  std::string label;  // "all", "index", "PIP", "index PIP"
  std::vector<MatchedPair> pairs;
  LimitsOfAgreement loa;
  RepeatedLimits repeated;
  Line proportional;
  Accuracy accuracy;
  Icc icc;
};

struct AgreementReport {
  AgreementOptions options;
  Matching matching;
  std::vector<GroupResult> groups;  // groups[0] is "all"
};

// The repeated-measures limits cluster the pairs by subject and hand: the joints nested in one
// hand.
GroupResult analyse_group(Grouping grouping, std::string label, std::vector<MatchedPair> pairs,
                          const LoaOptions& options,
                          RepeatedEstimator estimator = RepeatedEstimator::kBlandAltman2007);
AgreementReport analyse_agreement(Matching matching, const AgreementOptions& options);

// Display rank of a finger or joint name (known names first, in anatomical order).
int finger_rank(const std::string& finger);
int joint_rank(const std::string& joint);

}  // namespace hs::stats
