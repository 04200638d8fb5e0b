// For the measure tests: a measured angles.csv against a capture's truth/angles.csv, the subject
// and hand ignored (the test names neither), as the mean absolute difference over the joints
// both have, every reading with a value (ok and wide: an accuracy check, not the verdicts').
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "handsplatter/stats/angle_table.h"

namespace hs::testing {

struct AngleAgreement {
  std::size_t joints = 0;
  double mae_deg = 0;
};

inline AngleAgreement agreement_with_truth(const std::filesystem::path& truth_csv,
                                           const std::filesystem::path& measured_csv) {
  stats::AngleTable truth = stats::read_angle_table(truth_csv);
  stats::AngleTable measured = stats::read_angle_table(measured_csv);
  truth.has_hand = measured.has_hand = false;
  for (auto* t : {&truth, &measured}) {
    for (auto& row : t->rows) {
      row.key.hand.clear();
      row.key.subject = "s";
    }
  }
  const auto matching = stats::match_tables(truth, measured, {"ok", "wide"});
  AngleAgreement a;
  a.joints = matching.pairs.size();
  for (const auto& pair : matching.pairs) a.mae_deg += std::abs(pair.difference());
  if (a.joints > 0) a.mae_deg /= a.joints;
  return a;
}

}  // namespace hs::testing
