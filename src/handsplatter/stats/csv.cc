#include "handsplatter/stats/csv.h"

#include "handsplatter/core/error.h"

namespace hs::stats {

CsvReader::CsvReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

int CsvReader::get() { return in_.get(); }

bool CsvReader::next(CsvRecord& record) {
  if (!started_) {
    started_ = true;
    // UTF-8 byte-order mark, as Excel writes "CSV UTF-8".
    if (in_.peek() == 0xEF) {
      const char bom[3] = {'\xEF', '\xBB', '\xBF'};
      for (char b : bom) {
        if (in_.peek() != static_cast<unsigned char>(b)) {
          throw Error("unexpected byte at the start of the file (not a UTF-8 byte-order mark)",
                      at_line(source_, 1));
        }
        get();
      }
    }
  }
  record.fields.clear();
  // Skip empty lines (LF or CRLF alone).
  for (;;) {
    const int c = in_.peek();
    if (c == EOF) return false;
    if (c == '\n') {
      get();
      ++line_;
    } else if (c == '\r') {
      get();
      if (in_.peek() == '\n') get();
      ++line_;
    } else {
      break;
    }
  }
  record.line = line_;
  std::string field;
  bool quoted = false;      // inside a quoted field
  bool was_quoted = false;  // the current field started with a quote
  auto push = [&] {
    if (record.fields.size() >= kMaxCsvFields) {
      throw Error("more than " + std::to_string(kMaxCsvFields) + " fields in a record",
                  at_line(source_, record.line));
    }
    record.fields.push_back(std::move(field));
    field.clear();
    was_quoted = false;
  };
  for (;;) {
    const int c = get();
    if (c == EOF) {
      if (quoted) {
        throw Error("unterminated quoted field (the file ends inside quotes)",
                    at_line(source_, record.line));
      }
      push();
      return true;
    }
    if (quoted) {
      if (c == '"') {
        if (in_.peek() == '"') {
          get();
          field += '"';
        } else {
          quoted = false;
        }
        continue;
      }
      if (c == '\n') ++line_;
      field += static_cast<char>(c);
    } else if (c == ',') {
      push();
      continue;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && in_.peek() == '\n') get();
      ++line_;
      push();
      return true;
    } else if (c == '"') {
      if (!field.empty() || was_quoted) {
        throw Error("quote inside an unquoted field (quote the whole field and double the quote)",
                    at_line(source_, line_));
      }
      quoted = true;
      was_quoted = true;
      continue;
    } else {
      if (was_quoted) {
        throw Error("text after the closing quote of a field", at_line(source_, line_));
      }
      field += static_cast<char>(c);
    }
    if (field.size() > kMaxCsvField) {
      throw Error("field longer than " + std::to_string(kMaxCsvField) + " bytes",
                  at_line(source_, line_));
    }
  }
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace hs::stats
