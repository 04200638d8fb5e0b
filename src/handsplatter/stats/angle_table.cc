#include "handsplatter/stats/angle_table.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "handsplatter/core/error.h"
#include "handsplatter/stats/csv.h"

namespace hs::stats {

namespace {

constexpr double kMaxAbsAngle = 360.0;

std::string trim(const std::string& s) {
  const auto not_space = [](unsigned char c) { return !std::isspace(c); };
  auto begin = std::find_if(s.begin(), s.end(), not_space);
  auto end = std::find_if(s.rbegin(), s.rend(), not_space).base();
  return begin < end ? std::string(begin, end) : std::string();
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

struct Columns {
  int subject = -1;
  int hand = -1;
  int finger = -1;
  int joint = -1;
  int angle = -1;
  int qc = -1;
  int low = -1, high = -1;
};

Columns find_columns(const CsvRecord& header, const std::string& source) {
  Columns c;
  std::map<std::string, int*> wanted = {{"subject", &c.subject},
                                        {"hand", &c.hand},
                                        {"finger", &c.finger},
                                        {"joint", &c.joint},
                                        {"angle_deg", &c.angle},
                                        {"qc", &c.qc},
                                        {"ci95_low", &c.low},
                                        {"ci95_high", &c.high}};
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    auto it = wanted.find(lower(trim(header.fields[i])));
    if (it == wanted.end()) continue;
    if (*it->second >= 0) {
      throw Error("column '" + it->first + "' appears twice in the header",
                  at_line(source, header.line));
    }
    *it->second = static_cast<int>(i);
  }
  for (const char* name : {"subject", "finger", "joint", "angle_deg"}) {
    if (*wanted[name] < 0) {
      throw Error(std::string("missing column '") + name +
                      "' (the header needs subject, finger, joint, angle_deg; hand is optional)",
                  at_line(source, header.line));
    }
  }
  return c;
}

std::optional<double> parse_angle(const std::string& raw, const std::string& column,
                                  const std::string& source, std::uint64_t line) {
  const std::string text = trim(raw);
  if (text.empty() || lower(text) == "na") return std::nullopt;
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (*begin == '+') ++begin;  // from_chars refuses a leading plus; spreadsheets write one
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) {
    throw Error(column + " '" + text + "' is not a number (leave it empty to exclude the row)",
                at_line(source, line));
  }
  if (!(std::abs(value) <= kMaxAbsAngle)) {
    throw Error(column + " " + text + " is outside [-360, 360] degrees", at_line(source, line));
  }
  return value;
}

}  // namespace

std::string AngleKey::to_string() const {
  std::string s = "subject " + subject;
  if (!hand.empty()) s += " hand " + hand;
  return s + " finger " + finger + " joint " + joint;
}

AngleTable read_angle_table(std::istream& in, const std::string& source) {
  CsvReader csv(in, source);
  CsvRecord record;
  if (!csv.next(record)) throw Error("empty file (expected a header row)", source);
  const Columns columns = find_columns(record, source);
  const std::size_t width = record.fields.size();
  AngleTable table;
  table.source = source;
  table.has_hand = columns.hand >= 0;
  while (csv.next(record)) {
    // Spreadsheets export the blank rows of a range as ",,,,": skip them.
    const bool blank = std::all_of(record.fields.begin(), record.fields.end(),
                                   [](const std::string& f) { return trim(f).empty(); });
    if (blank) continue;
    if (record.fields.size() != width) {
      throw Error("row has " + std::to_string(record.fields.size()) + " fields, the header " +
                      std::to_string(width),
                  at_line(source, record.line));
    }
    AngleRow row;
    row.line = record.line;
    row.key.subject = trim(record.fields[columns.subject]);
    if (table.has_hand) row.key.hand = lower(trim(record.fields[columns.hand]));
    row.key.finger = lower(trim(record.fields[columns.finger]));
    row.key.joint = upper(trim(record.fields[columns.joint]));
    for (const auto& [name, value] :
         {std::pair{"subject", &row.key.subject}, std::pair{"finger", &row.key.finger},
          std::pair{"joint", &row.key.joint}}) {
      if (value->empty()) throw Error(std::string("empty ") + name, at_line(source, record.line));
    }
    if (table.has_hand && row.key.hand.empty()) {
      throw Error("empty hand (the table has a hand column)", at_line(source, record.line));
    }
    row.angle_deg = parse_angle(record.fields[columns.angle], "angle_deg", source, record.line);
    if (columns.qc >= 0) row.qc = lower(trim(record.fields[columns.qc]));
    if (columns.low >= 0 && columns.high >= 0) {
      row.ci95_low = parse_angle(record.fields[columns.low], "ci95_low", source, record.line);
      row.ci95_high = parse_angle(record.fields[columns.high], "ci95_high", source, record.line);
      if (row.ci95_low.has_value() != row.ci95_high.has_value() ||
          (row.ci95_low && *row.ci95_low > *row.ci95_high)) {
        throw Error("ci95_low and ci95_high are not an interval (both or neither, low <= high)",
                    at_line(source, record.line));
      }
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

AngleTable read_angle_table(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open file", path.string());
  return read_angle_table(in, path.string());
}

namespace {

AngleKey match_key(const AngleKey& key, bool by_hand) {
  AngleKey k = key;
  if (!by_hand) k.hand.clear();
  return k;
}

std::map<AngleKey, const AngleRow*> index_rows(const AngleTable& table, bool by_hand) {
  std::map<AngleKey, const AngleRow*> index;
  for (const AngleRow& row : table.rows) {
    const auto [it, inserted] = index.emplace(match_key(row.key, by_hand), &row);
    if (!inserted) {
      const std::string why = table.has_hand && !by_hand
                                  ? " (the other table has no hand column to tell them apart)"
                                  : "";
      throw Error("duplicate row for " + it->first.to_string() + ", first at line " +
                      std::to_string(it->second->line) + why,
                  at_line(table.source, row.line));
    }
  }
  return index;
}

}  // namespace

Matching match_tables(const AngleTable& reference, const AngleTable& measured,
                      const std::vector<std::string>& include) {
  auto included = [&](const AngleRow& row) {
    return row.qc.empty() || std::find(include.begin(), include.end(), row.qc) != include.end();
  };
  Matching m;
  m.by_hand = reference.has_hand && measured.has_hand;
  const auto ref_index = index_rows(reference, m.by_hand);
  const auto meas_index = index_rows(measured, m.by_hand);
  for (const AngleRow& ref : reference.rows) {
    const AngleKey key = match_key(ref.key, m.by_hand);
    const auto it = meas_index.find(key);
    if (it == meas_index.end()) {
      m.unmatched.push_back({Side::kReference, ref});
      continue;
    }
    const AngleRow& meas = *it->second;
    if (!ref.angle_deg) m.excluded.push_back({Side::kReference, ref});
    if (!meas.angle_deg) m.excluded.push_back({Side::kMeasured, meas});
    const bool ref_in = included(ref), meas_in = included(meas);
    if (ref.angle_deg && !ref_in) m.left_out.push_back({Side::kReference, ref});
    if (meas.angle_deg && !meas_in) m.left_out.push_back({Side::kMeasured, meas});
    if (ref.angle_deg && meas.angle_deg && ref_in && meas_in) {
      m.pairs.push_back({key, *ref.angle_deg, *meas.angle_deg, ref.line, meas.line, meas.ci95_low,
                         meas.ci95_high});
    }
  }
  for (const AngleRow& meas : measured.rows) {
    if (!ref_index.count(match_key(meas.key, m.by_hand))) {
      m.unmatched.push_back({Side::kMeasured, meas});
    }
  }
  return m;
}

std::vector<std::string> parse_included_verdicts(const std::string& comma_list, const std::string& option) {
  std::vector<std::string> verdicts;
  std::stringstream in(comma_list);
  std::string item;
  while (std::getline(in, item, ',')) {
    item = lower(trim(item));
    if (item != "ok" && item != "wide") {
      throw UsageError("'" + item + "' is not a verdict with a value (ok, wide)", option);
    }
    if (std::find(verdicts.begin(), verdicts.end(), item) == verdicts.end()) verdicts.push_back(item);
  }
  if (verdicts.empty()) throw UsageError("no verdict given (ok, or ok,wide)", option);
  return verdicts;
}

}  // namespace hs::stats
