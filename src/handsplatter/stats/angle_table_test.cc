#include "handsplatter/stats/angle_table.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "handsplatter/core/error.h"

namespace hs::stats {
namespace {

AngleTable parse(const std::string& text, const std::string& name = "t.csv") {
  std::istringstream in(text);
  return read_angle_table(in, name);
}

std::string table_error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(AngleTable, ColumnsInAnyOrderExtraColumnsAndExclusions) {
  const AngleTable t = parse(
      "note,Angle_Deg,joint,finger,subject\n"
      "x,12.5,pip,Index, s1 \n"
      "\"y, z\",,MCP,index,s1\n"
      ",NA,dip,index,s1\n"
      ",+3e1,IP,thumb,s2\n"
      ", ,,,\n");
  EXPECT_FALSE(t.has_hand);
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(t.rows[0].key.subject, "s1");
  EXPECT_EQ(t.rows[0].key.finger, "index");
  EXPECT_EQ(t.rows[0].key.joint, "PIP");
  EXPECT_DOUBLE_EQ(*t.rows[0].angle_deg, 12.5);
  EXPECT_EQ(t.rows[0].line, 2u);
  EXPECT_FALSE(t.rows[1].angle_deg.has_value());
  EXPECT_FALSE(t.rows[2].angle_deg.has_value());
  EXPECT_DOUBLE_EQ(*t.rows[3].angle_deg, 30.0);
}

TEST(AngleTable, MalformedInputNamesFileAndLine) {
  EXPECT_EQ(table_error_of("subject,finger,angle_deg\ns1,index,3\n"),
            "missing column 'joint' (the header needs subject, finger, joint, angle_deg; hand is "
            "optional): t.csv line 1");
  EXPECT_EQ(table_error_of("subject,finger,joint,angle_deg\ns1,index,PIP,12..5\n"),
            "angle_deg '12..5' is not a number (leave it empty to exclude the row): t.csv line 2");
  EXPECT_EQ(table_error_of("subject,finger,joint,angle_deg\ns1,index,PIP,1\ns1,index,PIP\n"),
            "row has 3 fields, the header 4: t.csv line 3");
  EXPECT_NE(table_error_of("subject,finger,joint,angle_deg\ns1,index,PIP,400\n").find("outside"),
            std::string::npos);
  EXPECT_NE(table_error_of("subject,finger,joint,angle_deg\ns1,index,PIP,nan\n").find("line 2"),
            std::string::npos);
  EXPECT_NE(table_error_of("subject,finger,joint,angle_deg\n,index,PIP,1\n").find("empty subject"),
            std::string::npos);
  EXPECT_NE(table_error_of("subject,finger,joint,joint,angle_deg\n").find("twice"), std::string::npos);
  EXPECT_EQ(table_error_of(""), "empty file (expected a header row): t.csv");
}

TEST(AngleTable, MatchingReportsUnmatchedAndExcludedRows) {
  const AngleTable ref = parse(
      "subject,hand,finger,joint,angle_deg\n"
      "s1,left,index,PIP,40\n"
      "s1,right,index,PIP,42\n"
      "s1,left,index,DIP,\n"
      "s2,left,ring,MCP,10\n",
      "ref.csv");
  const AngleTable meas = parse(
      "subject,hand,finger,joint,angle_deg\n"
      "s1,right,index,PIP,45\n"
      "s1,left,index,PIP,38\n"
      "s1,left,index,DIP,20\n"
      "s3,left,ring,MCP,11\n",
      "meas.csv");
  const Matching m = match_tables(ref, meas);
  EXPECT_TRUE(m.by_hand);
  ASSERT_EQ(m.pairs.size(), 2u);
  EXPECT_EQ(m.pairs[0].key.hand, "left");
  EXPECT_DOUBLE_EQ(m.pairs[0].difference(), -2.0);  // measured - reference
  EXPECT_DOUBLE_EQ(m.pairs[1].difference(), 3.0);
  EXPECT_EQ(m.pairs[1].measured_line, 2u);
  ASSERT_EQ(m.excluded.size(), 1u);
  EXPECT_EQ(m.excluded[0].side, Side::kReference);
  EXPECT_EQ(m.excluded[0].row.line, 4u);
  ASSERT_EQ(m.unmatched.size(), 2u);
  EXPECT_EQ(m.unmatched[0].side, Side::kReference);
  EXPECT_EQ(m.unmatched[0].row.key.subject, "s2");
  EXPECT_EQ(m.unmatched[1].side, Side::kMeasured);
  EXPECT_EQ(m.unmatched[1].row.key.subject, "s3");
}

TEST(AngleTable, VerdictsNotIncludedAreLeftOutAndCounted) {
  const AngleTable reference = parse(
      "subject,finger,joint,angle_deg\n"
      "s1,index,PIP,40\n"
      "s1,index,DIP,20\n"
      "s1,small,PIP,50\n");
  const AngleTable measured = parse(
      "subject,finger,joint,angle_deg,qc,why\n"
      "s1,index,PIP,42,ok,\n"
      "s1,index,DIP,31,Wide,95% interval of 30 deg\n"
      "s1,small,PIP,,failed,too few views\n");
  EXPECT_EQ(measured.rows[1].qc, "wide");
  const Matching ok = match_tables(reference, measured);
  ASSERT_EQ(ok.pairs.size(), 1u);
  EXPECT_EQ(ok.pairs[0].key.joint, "PIP");
  ASSERT_EQ(ok.left_out.size(), 1u);
  EXPECT_EQ(ok.left_out[0].row.key.joint, "DIP");
  EXPECT_EQ(ok.excluded.size(), 1u);  // the failed one: no value
  const Matching both = match_tables(reference, measured, parse_included_verdicts("wide, OK", "--include"));
  EXPECT_EQ(both.pairs.size(), 2u);
  EXPECT_TRUE(both.left_out.empty());
  // A table without a qc column (a goniometer's) is never left out.
  EXPECT_EQ(match_tables(measured, reference).pairs.size(), 1u);
  for (const char* bad : {"", "failed", "ok,maybe"}) {
    EXPECT_THROW(parse_included_verdicts(bad, "--include"), UsageError) << bad;
  }
}

TEST(AngleTable, DuplicatesAreErrorsNamingBothLines) {
  const AngleTable dup = parse("subject,finger,joint,angle_deg\ns1,index,PIP,1\ns1,Index,pip,2\n");
  const AngleTable other = parse("subject,finger,joint,angle_deg\ns1,index,PIP,1\n");
  try {
    match_tables(dup, other);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "duplicate row for subject s1 finger index joint PIP, first at line 2: t.csv line 3");
  }
  // Both hands of one subject collide when the other table cannot tell them apart.
  const AngleTable hands =
      parse("subject,hand,finger,joint,angle_deg\ns1,left,index,PIP,1\ns1,right,index,PIP,2\n");
  EXPECT_THROW(match_tables(hands, other), Error);
}

// The fuzzer's seed files are real tables in the two spellings a spreadsheet writes.
TEST(AngleTable, FuzzSeedsAreValidTables) {
  const std::filesystem::path dir = std::filesystem::path(HS_TEST_SOURCE_DIR) /
                                    "src/handsplatter/stats/testdata/fuzz_angle_table";
  const AngleTable a = read_angle_table(dir / "bom_crlf_hand.csv");
  EXPECT_TRUE(a.has_hand);
  ASSERT_EQ(a.rows.size(), 3u);
  EXPECT_FALSE(a.rows[1].angle_deg.has_value());
  EXPECT_EQ(a.rows[2].key.to_string(), "subject S01 hand right finger thumb joint IP");
  EXPECT_DOUBLE_EQ(*a.rows[2].angle_deg, -4.0);
  const AngleTable b = read_angle_table(dir / "quoted_any_order.csv");
  ASSERT_EQ(b.rows.size(), 3u);
  EXPECT_EQ(b.rows[0].key.subject, "S 02");
  EXPECT_EQ(b.rows[2].key.subject, "S \"02\"");
  EXPECT_DOUBLE_EQ(*b.rows[2].angle_deg, 7.0);
}

}  // namespace
}  // namespace hs::stats
