#include "handsplatter/io/text_reader.h"

#include <limits>

namespace hs::io_detail {

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

bool LineReader::next_line(std::string_view& line) {
  if (pos_ >= data_.size()) return false;
  std::size_t end = data_.find('\n', pos_);
  if (end == std::string_view::npos) end = data_.size();
  line = data_.substr(pos_, end - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end + 1;
  ++line_;
  return true;
}

bool LineReader::next_data_line(std::string_view& line) {
  while (next_line(line)) {
    const std::string_view t = trim(line);
    if (!t.empty() && t.front() != '#') {
      line = t;
      return true;
    }
  }
  return false;
}

bool Tokens::next(std::string_view& token) {
  while (!rest_.empty() && is_blank(rest_.front())) rest_.remove_prefix(1);
  if (rest_.empty()) return false;
  std::size_t n = 0;
  while (n < rest_.size() && !is_blank(rest_[n])) ++n;
  token = rest_.substr(0, n);
  rest_.remove_prefix(n);
  return true;
}

bool Tokens::at_end() {
  rest_ = trim(rest_);
  return rest_.empty();
}

std::string_view Tokens::rest() {
  const std::string_view r = trim(rest_);
  rest_ = {};
  return r;
}

void Tokens::expect_end() {
  std::string_view extra;
  if (next(extra)) throw Error("unexpected extra value '" + std::string(extra) + "'", where_);
}

std::string_view Tokens::word(const char* what) {
  std::string_view token;
  if (!next(token)) throw Error(std::string("line ends before ") + what, where_);
  return token;
}

double Tokens::f64(const char* what) {
  const std::string_view token = word(what);
  double value = 0;
  if (!parse_number(token, value)) {
    throw Error(std::string(what) + " is not a number: '" + std::string(token) + "'", where_);
  }
  return value;
}

std::int64_t Tokens::i64(const char* what) {
  const std::string_view token = word(what);
  std::int64_t value = 0;
  if (!parse_number(token, value)) {
    throw Error(std::string(what) + " is not an integer: '" + std::string(token) + "'", where_);
  }
  return value;
}

std::uint64_t Tokens::u64(const char* what) {
  const std::string_view token = word(what);
  std::uint64_t value = 0;
  if (!parse_number(token, value)) {
    throw Error(std::string(what) + " is not a non-negative integer: '" + std::string(token) + "'",
                where_);
  }
  return value;
}

std::uint32_t Tokens::u32(const char* what) {
  const std::uint64_t value = u64(what);
  if (value > std::numeric_limits<std::uint32_t>::max()) {
    throw Error(std::string(what) + " " + std::to_string(value) + " does not fit in 32 bits", where_);
  }
  return static_cast<std::uint32_t>(value);
}

}  // namespace hs::io_detail
