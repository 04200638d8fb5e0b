// Records of a comma-separated file as spreadsheets write it (RFC 4180): fields may be quoted,
// quotes inside are doubled, quoted fields may hold commas and line breaks; lines end in LF or
// CRLF; a UTF-8 byte-order mark before the first record is skipped; empty lines are skipped.
//
//   CsvReader csv(stream, "angles.csv");
//   CsvRecord record;
//   while (csv.next(record)) use(record.fields, record.line);
//
// `line` is the 1-based line the record starts on, for error messages. Malformed quoting and
// oversized fields throw hs::Error with "file line N". Not thread-safe (one reader, one stream).
#pragma once

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace hs::stats {

struct CsvRecord {
  std::vector<std::string> fields;
  std::uint64_t line = 0;
};

class CsvReader {
 public:
  CsvReader(std::istream& in, std::string source);

  // False at the end of the input.
  bool next(CsvRecord& record);

 private:
  int get();
  std::istream& in_;
  std::string source_;
  std::uint64_t line_ = 1;
  bool started_ = false;
};

// A field as a spreadsheet reads it back: quoted, its quotes doubled, when it holds a comma, a
// quote or a line break; as it is otherwise.
std::string csv_field(const std::string& s);

// A field longer than this is not an angle table: refuse it rather than buffer the file.
inline constexpr std::size_t kMaxCsvField = 4096;
inline constexpr std::size_t kMaxCsvFields = 256;

}  // namespace hs::stats
