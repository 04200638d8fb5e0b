// study.html: one self-contained page for a study the workflow ran: which hands were measured
// and which failed (and why), the agreement with the goniometer per finger and joint with its
// Bland-Altman plots, the paper's Table I sweep, and each hand's angles with a link to its
// report.html.
//
//   write_text_atomic(out / "study.html", study_page_html(load_study_page(out)));
//
// load_study_page reads what the workflow wrote into its output folder (workflow.json,
// manifest.csv, hands/S/H/outcome.json, cohort/angles.csv, sweep/table1.csv) and recomputes the
// agreement from the cohort's table and the reference with the same functions `agreement` uses,
// so the page and agreement/ cannot disagree. A missing or malformed file is an hs::Error naming
// it. study_page_html is pure.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "handsplatter/stats/agreement.h"
#include "handsplatter/study/study.h"

namespace hs {

struct SweepRow {  // one row of sweep/table1.csv
  std::string radius, iterations;
  int n = 0;
  double bias = 0.0, upper = 0.0, lower = 0.0;
  bool narrowest = false;
};

struct StudyPage {
  std::vector<study::StudyHand> hands;
  std::vector<study::HandOutcome> outcomes;  // one per hand, same order
  stats::AngleTable angles;                  // the cohort's, default method
  std::string reference;                     // its file name; empty without one
  std::string include = "ok";                // the verdicts compared with it
  std::size_t left_out = 0;                  // readings with a value whose verdict is not included
  std::optional<stats::AgreementReport> agreement;
  std::vector<SweepRow> sweep;
};

StudyPage load_study_page(const std::filesystem::path& out_dir);
std::string study_page_html(const StudyPage& page);

}  // namespace hs
