// Line- and token-wise reading of a text file held in memory (internal to io).
//
// Errors name the file and the 1-based line: "<name> line N". Numbers are parsed with
// std::from_chars, so a token must be a whole number of the asked type ("1.5x" and "" fail) and
// NaN or inf pass only where the caller accepts them. Lines may end in \n or \r\n.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

#include "handsplatter/core/error.h"

namespace hs::io_detail {

// C's isspace in the "C" locale, without the locale.
inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

class LineReader {
 public:
  LineReader(std::string_view data, std::string name) : data_(data), name_(std::move(name)) {}

  // The next line, whatever it holds; false at the end of the file.
  bool next_line(std::string_view& line);
  // The next line that is neither blank nor a '#' comment.
  bool next_data_line(std::string_view& line);

  std::uint64_t line_number() const { return line_; }
  const std::string& name() const { return name_; }
  std::string where() const { return at_line(name_, line_); }

 private:
  std::string_view data_;
  std::string name_;
  std::size_t pos_ = 0;
  std::uint64_t line_ = 0;
};

class Tokens {
 public:
  Tokens(std::string_view line, std::string where) : rest_(line), where_(std::move(where)) {}

  bool next(std::string_view& token);
  bool at_end();
  // The rest of the line with surrounding blanks removed (an image name may hold spaces).
  std::string_view rest();
  void expect_end();

  std::string_view word(const char* what);
  double f64(const char* what);
  std::int64_t i64(const char* what);
  std::uint64_t u64(const char* what);
  std::uint32_t u32(const char* what);

  const std::string& where() const { return where_; }

 private:
  std::string_view rest_;
  std::string where_;
};

std::string_view trim(std::string_view s);

// Whole-token number parsing; false when `token` is not exactly one number of type T.
template <typename T>
bool parse_number(std::string_view token, T& value) {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  // from_chars rejects a leading '+', which some writers emit.
  if (*first == '+' && token.size() > 1) ++first;
  const auto [end, ec] = std::from_chars(first, last, value);
  return ec == std::errc() && end == last;
}

}  // namespace hs::io_detail
