// Joint-angle tables as study teams keep them (goniometer readings, HandSplatter's angles.csv),
// and the pairing of a reference table with a measured one.
//
// Format: CSV with a header row naming at least subject, finger, joint, angle_deg (any order,
// any case; `hand` optional; other columns ignored). Keys are trimmed; finger and hand are
// compared in lower case, joint in upper case ("Index" = "index", "pip" = "PIP"). angle_deg is a
// number in degrees within [-360, 360]; an empty cell or NA means "excluded" (kept, reported).
// Rows whose cells are all empty (",,,," from a spreadsheet) are skipped. An optional `qc` column
// holds HandSplatter's verdict of each reading (ok, wide, failed; angles.csv since format 3):
// matching pairs only the verdicts asked for (default ok) and returns the others as left out.
// Optional ci95_low and ci95_high columns (numbers, or empty) give a reading's 95% interval.
// Anything else is an hs::Error with "file line N": a missing column, a short row, a bad number.
//
//   AngleTable ref = read_angle_table("goniometer.csv");
//   Matching m = match_tables(ref, read_angle_table("angles.csv"));
//   for (const MatchedPair& p : m.pairs) use(p.measured - p.reference);
//
// Matching is on (subject, hand, finger, joint) when both tables have a hand column, else on
// (subject, finger, joint). A key twice in one table is an hs::Error naming both lines. Rows with
// no partner and rows excluded on either side are returned, never dropped silently.
#pragma once

#include <cstdint>
#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace hs::stats {

struct AngleKey {
  std::string subject;
  std::string hand;  // empty when the table has no hand column
  std::string finger;
  std::string joint;

  auto operator<=>(const AngleKey&) const = default;
  std::string to_string() const;  // "subject S hand H finger F joint J"
};

struct AngleRow {
  AngleKey key;
  std::optional<double> angle_deg;  // nullopt: excluded
  std::string qc;                   // the qc column, lower case; empty without one
  std::optional<double> ci95_low, ci95_high;  // the ci95_low / ci95_high columns, when given
  std::uint64_t line = 0;
};

struct AngleTable {
  std::string source;  // file name, for messages
  bool has_hand = false;
  std::vector<AngleRow> rows;
};

AngleTable read_angle_table(std::istream& in, const std::string& source);
AngleTable read_angle_table(const std::filesystem::path& path);

struct MatchedPair {
  AngleKey key;  // hand empty when matched without hands
  double reference = 0.0;
  double measured = 0.0;
  std::uint64_t reference_line = 0;
  std::uint64_t measured_line = 0;
  std::optional<double> measured_low, measured_high;  // the measured row's 95% interval

  double difference() const { return measured - reference; }
  double mean() const { return (measured + reference) / 2.0; }
};

enum class Side { kReference, kMeasured };

struct UnpairedRow {
  Side side;
  AngleRow row;
};

struct Matching {
  bool by_hand = false;
  std::vector<MatchedPair> pairs;      // in the reference table's order
  std::vector<UnpairedRow> unmatched;  // a key only one table has
  std::vector<UnpairedRow> excluded;   // a key both have, excluded on this side
  std::vector<UnpairedRow> left_out;   // a value whose qc is not among the verdicts included
};

// `include`: the qc verdicts a row with a value may have to be paired (rows of a table without a
// qc column always may).
Matching match_tables(const AngleTable& reference, const AngleTable& measured,
                      const std::vector<std::string>& include = {"ok"});

// "ok" or "ok,wide" (any order, any case) as match_tables' `include`; anything else is an
// hs::UsageError naming `option`.
std::vector<std::string> parse_included_verdicts(const std::string& comma_list, const std::string& option);

}  // namespace hs::stats
