#include "handsplatter/stats/agreement_output.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "handsplatter/core/file_util.h"
#include "handsplatter/stats/csv.h"

namespace hs::stats {
namespace {

AgreementReport small_report(RepeatedEstimator estimator = RepeatedEstimator::kBlandAltman2007) {
  std::istringstream ref(
      "subject,finger,joint,angle_deg\n"
      "a,index,PIP,10\na,index,DIP,20\nb,index,PIP,30\nb,index,DIP,40\nc,index,PIP,50\n"
      "c,thumb,IP,15\n");
  std::istringstream meas(
      "subject,finger,joint,angle_deg\n"
      "a,index,PIP,12\na,index,DIP,19\nb,index,PIP,35\nb,index,DIP,41\nc,index,PIP,49\n"
      "c,thumb,IP,17\n");
  AgreementOptions options;
  options.groupings = {Grouping::kFinger};
  options.repeated = estimator;
  return analyse_agreement(
      match_tables(read_angle_table(ref, "ref.csv"), read_angle_table(meas, "meas.csv")), options);
}

// Each table block: a title line, then header, rules and rows padded to one width.
TEST(AgreementOutput, TerminalTablesAreAlignedAndShowMissingStatistics) {
  const std::string text = format_agreement_table(small_report(), PrintedCi::kExact);
  std::istringstream lines(text);
  std::string line;
  std::vector<std::vector<std::string>> blocks;
  bool in_block = false;
  while (std::getline(lines, line)) {
    if (line.rfind("group", 0) == 0) {
      blocks.emplace_back();
      in_block = true;
    } else if (line.empty()) {
      in_block = false;
    }
    if (in_block) blocks.back().push_back(line);
  }
  ASSERT_EQ(blocks.size(), 3u);
  for (const auto& block : blocks) {
    ASSERT_EQ(block.size(), 6u);  // header, rule, all, rule, thumb, index
    EXPECT_EQ(block[1], std::string(block[0].size(), '-'));
    EXPECT_EQ(block[3], block[1]);
    for (const std::string& row : block) EXPECT_EQ(row.size(), block[0].size()) << row;
  }
  // The thumb has one pair: no SD, no limits, no ICC.
  std::istringstream thumb_row(blocks[0][4]);
  std::vector<std::string> cells;
  for (std::string cell; thumb_row >> cell;) cells.push_back(cell);
  EXPECT_EQ(cells, (std::vector<std::string>{"thumb", "1", "2.00", "-", "-", "-", "-"}));
  EXPECT_NE(text.find("exact (Carkeet 2015"), std::string::npos);
}

TEST(AgreementOutput, CsvRoundTripsEveryNumber) {
  const AgreementReport report = small_report();
  std::ostringstream out;
  write_agreement_csv(out, report);
  std::istringstream in(out.str());
  CsvReader csv(in, "out.csv");
  CsvRecord header;
  ASSERT_TRUE(csv.next(header));
  std::vector<CsvRecord> rows;
  CsvRecord r;
  while (csv.next(r)) rows.push_back(r);
  ASSERT_EQ(rows.size(), report.groups.size());
  for (const CsvRecord& row : rows) EXPECT_EQ(row.fields.size(), header.fields.size());
  EXPECT_EQ(header.fields[3], "bias");
  EXPECT_EQ(std::stod(rows[0].fields[3]), report.groups[0].loa.bias);  // shortest round-trip text
  EXPECT_EQ(header.fields[10], "loa_lower_exact_high");
  EXPECT_EQ(std::stod(rows[0].fields[10]), report.groups[0].loa.lower_exact.upper);
  EXPECT_EQ(rows[1].fields[1], "thumb");
  EXPECT_EQ(rows[1].fields[6], "");  // SD of one pair
}

TEST(AgreementOutput, JsonHasBothIntervalKindsAndNullForMissing) {
  const AgreementReport report = small_report();
  const nlohmann::json j = agreement_json(report, PrintedCi::kApprox);
  EXPECT_EQ(j["printed_ci"], "approximate (Bland & Altman 1999)");
  EXPECT_EQ(j["pairs"], 6);
  const auto& all = j["groups"][0];
  EXPECT_EQ(all["group"], "all");
  EXPECT_DOUBLE_EQ(all["limits_of_agreement"]["upper_ci_exact"][1].get<double>(),
                   report.groups[0].loa.upper_exact.upper);
  EXPECT_DOUBLE_EQ(all["limits_of_agreement"]["upper_ci_approx"][0].get<double>(),
                   report.groups[0].loa.upper_approx.lower);
  EXPECT_TRUE(j["groups"][1]["limits_of_agreement"]["sd"].is_null());
  ASSERT_EQ(j["matched"].size(), 6u);
  EXPECT_EQ(j["matched"][2]["difference"], 5.0);  // b index PIP: 35 - 30
  EXPECT_EQ(j["matched"][2]["measured_line"], 4);
}

// Subjects a and b have two pairs, c one in the index group: unbalanced, so the estimators differ,
// and every output says which one it used.
TEST(AgreementOutput, EveryOutputNamesTheRepeatedMeasuresEstimator) {
  for (RepeatedEstimator e : {RepeatedEstimator::kBlandAltman2007, RepeatedEstimator::kZou2013}) {
    const AgreementReport report = small_report(e);
    const std::string name = estimator_name(e);
    EXPECT_NE(format_agreement_table(report, PrintedCi::kExact).find("estimator " + name + ": "),
              std::string::npos);
    std::ostringstream csv;
    write_agreement_csv(csv, report);
    EXPECT_NE(csv.str().find(",rm_estimator\n"), std::string::npos);
    EXPECT_NE(csv.str().find("," + name + "\n"), std::string::npos);
    const nlohmann::json j = agreement_json(report, PrintedCi::kExact);
    EXPECT_EQ(j["repeated_estimator"], name);
    EXPECT_EQ(j["groups"][0]["repeated_measures"]["estimator"], name);
  }
  EXPECT_NE(small_report().groups[2].repeated.bias,
            small_report(RepeatedEstimator::kZou2013).groups[2].repeated.bias);
}

TEST(AgreementOutput, FilesAreWritten) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hs_agreement_output_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const AgreementReport report = small_report();
  write_agreement_csv(dir / "a.csv", report);
  write_agreement_json(dir / "a.json", report, PrintedCi::kExact);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "a.json"))["groups"].size(), 3u);
  EXPECT_NE(read_file(dir / "a.csv").find("finger,\"index\",5,"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hs::stats
