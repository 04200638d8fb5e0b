#include "handsplatter/io/ply_format.h"

#include <cassert>
#include <charconv>
#include <limits>
#include <unordered_set>

#include "handsplatter/core/error.h"
#include "handsplatter/io/byte_reader.h"
#include "handsplatter/io/text_reader.h"

namespace hs::io_detail {

namespace {

struct TypeName {
  const char* name;
  PlyType type;
};

// Both spellings of the 1.0 spec (char, uchar, ...) and the sized ones (int8, uint8, ...).
constexpr TypeName kTypeNames[] = {
    {"char", PlyType::kInt8},     {"int8", PlyType::kInt8},       {"uchar", PlyType::kUInt8},
    {"uint8", PlyType::kUInt8},   {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
    {"ushort", PlyType::kUInt16}, {"uint16", PlyType::kUInt16},   {"int", PlyType::kInt32},
    {"int32", PlyType::kInt32},   {"uint", PlyType::kUInt32},     {"uint32", PlyType::kUInt32},
    {"float", PlyType::kFloat32}, {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
    {"float64", PlyType::kFloat64},
};

PlyType parse_type(Tokens& tokens) {
  const std::string_view word = tokens.word("property type");
  const auto type = ply_type_from_name(word);
  if (!type) throw Error("unknown PLY property type '" + std::string(word) + "'", tokens.where());
  return *type;
}

}  // namespace

std::optional<PlyType> ply_type_from_name(std::string_view name) {
  for (const TypeName& t : kTypeNames) {
    if (name == t.name) return t.type;
  }
  return std::nullopt;
}

int ply_type_size(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUInt8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUInt16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUInt32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

bool ply_type_is_float(PlyType type) { return type == PlyType::kFloat32 || type == PlyType::kFloat64; }

std::string_view ply_format_name(PlyFormat format) {
  switch (format) {
    case PlyFormat::kAscii:
      return "ascii";
    case PlyFormat::kBinaryLittleEndian:
      return "binary_little_endian";
    case PlyFormat::kBinaryBigEndian:
      return "binary_big_endian";
  }
  return "?";
}

int PlyElement::find(std::string_view property) const {
  for (std::size_t i = 0; i < properties.size(); ++i) {
    if (properties[i].name == property) return static_cast<int>(i);
  }
  return -1;
}

int PlyHeader::find(std::string_view element) const {
  for (std::size_t i = 0; i < elements.size(); ++i) {
    if (elements[i].name == element) return static_cast<int>(i);
  }
  return -1;
}

PlyHeader parse_ply_header(std::string_view data, const std::string& name) {
  if (!(data.starts_with("ply\n") || data.starts_with("ply\r\n"))) {
    throw Error("not a PLY file (the first line is not 'ply')", at_byte(name, 0));
  }
  PlyHeader header;
  std::vector<std::unordered_set<std::string>> property_names;  // per element
  bool have_format = false;
  std::size_t pos = 0;
  std::uint64_t line_number = 0;
  while (pos < data.size()) {
    std::size_t end = data.find('\n', pos);
    if (end == std::string_view::npos) break;
    const std::string_view line = data.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (line_number == 1) continue;  // "ply"
    Tokens tokens(line, at_line(name, line_number));
    std::string_view keyword;
    if (!tokens.next(keyword)) continue;
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      if (!have_format) throw Error("PLY header has no format line", tokens.where());
      header.body_offset = pos;
      header.header_lines = line_number;
      return header;
    }
    if (keyword == "format") {
      const std::string_view format = tokens.word("format name");
      if (format == "ascii") {
        header.format = PlyFormat::kAscii;
      } else if (format == "binary_little_endian") {
        header.format = PlyFormat::kBinaryLittleEndian;
      } else if (format == "binary_big_endian") {
        header.format = PlyFormat::kBinaryBigEndian;
      } else {
        throw Error("unknown PLY format '" + std::string(format) + "'", tokens.where());
      }
      tokens.word("format version");
      have_format = true;
    } else if (keyword == "element") {
      PlyElement element;
      element.name = std::string(tokens.word("element name"));
      element.count = tokens.u64("element count");
      header.elements.push_back(std::move(element));
      property_names.emplace_back();
    } else if (keyword == "property") {
      if (header.elements.empty()) throw Error("PLY property before any element", tokens.where());
      PlyProperty property;
      std::string_view word;
      if (!tokens.next(word)) throw Error("line ends before property type", tokens.where());
      if (word == "list") {
        property.is_list = true;
        property.count_type = parse_type(tokens);
        if (ply_type_is_float(property.count_type)) {
          throw Error("PLY list count type must be an integer type", tokens.where());
        }
        property.type = parse_type(tokens);
      } else {
        const auto type = ply_type_from_name(word);
        if (!type) throw Error("unknown PLY property type '" + std::string(word) + "'", tokens.where());
        property.type = *type;
      }
      property.name = std::string(tokens.word("property name"));
      PlyElement& element = header.elements.back();
      // A set, not PlyElement::find, so a header with a huge property list stays linear.
      if (!property_names[header.elements.size() - 1].insert(property.name).second) {
        throw Error("duplicate PLY property '" + property.name + "'", tokens.where());
      }
      element.properties.push_back(std::move(property));
    } else {
      throw Error("unknown PLY header keyword '" + std::string(keyword) + "'", tokens.where());
    }
    tokens.expect_end();
  }
  throw Error("PLY header has no end_header line", at_line(name, line_number));
}

// The reading position in the body and the typed reads at it, ascii or binary.
struct PlyBodyReader::Cursor {
  PlyBodyReader& r;
  bool ascii;
  ByteOrder order;

  std::uint64_t position() {
    if (!ascii) return r.pos_;
    skip_blanks();
    return r.line_;
  }
  void skip_blanks() {
    while (r.pos_ < r.data_.size() && is_blank(r.data_[r.pos_])) {
      if (r.data_[r.pos_] == '\n') ++r.line_;
      ++r.pos_;
    }
  }
  std::string_view token() {
    skip_blanks();
    const std::size_t begin = r.pos_;
    while (r.pos_ < r.data_.size() && !is_blank(r.data_[r.pos_])) ++r.pos_;
    if (begin == r.pos_) throw Error("file ends early: more values expected", r.where(r.line_));
    return r.data_.substr(begin, r.pos_ - begin);
  }
  const char* take(int bytes) {
    if (static_cast<std::size_t>(bytes) > r.data_.size() - r.pos_) {
      throw Error("file ends early: " + std::to_string(bytes) + " more bytes needed, " +
                      std::to_string(r.data_.size() - r.pos_) + " left",
                  r.where(r.pos_));
    }
    const char* p = r.data_.data() + r.pos_;
    r.pos_ += static_cast<std::size_t>(bytes);
    return p;
  }

  float read_float(PlyType type) {
    if (ascii) {
      const std::string_view t = token();
      float value = 0;
      if (!parse_number(t, value)) {
        throw Error("not a number: '" + std::string(t) + "'", r.where(r.line_));
      }
      return value;
    }
    const char* p = take(ply_type_size(type));
    switch (type) {
      case PlyType::kInt8: return static_cast<float>(load_value<std::int8_t>(p, order));
      case PlyType::kUInt8: return static_cast<float>(load_value<std::uint8_t>(p, order));
      case PlyType::kInt16: return static_cast<float>(load_value<std::int16_t>(p, order));
      case PlyType::kUInt16: return static_cast<float>(load_value<std::uint16_t>(p, order));
      case PlyType::kInt32: return static_cast<float>(load_value<std::int32_t>(p, order));
      case PlyType::kUInt32: return static_cast<float>(load_value<std::uint32_t>(p, order));
      case PlyType::kFloat32: return load_value<float>(p, order);
      case PlyType::kFloat64: return static_cast<float>(load_value<double>(p, order));
    }
    return 0;
  }

  std::int64_t read_int(PlyType type) {
    if (ascii) {
      const std::string_view t = token();
      std::int64_t value = 0;
      if (!parse_number(t, value)) {
        throw Error("not an integer: '" + std::string(t) + "'", r.where(r.line_));
      }
      return value;
    }
    const std::uint64_t at = r.pos_;
    const char* p = take(ply_type_size(type));
    switch (type) {
      case PlyType::kInt8: return load_value<std::int8_t>(p, order);
      case PlyType::kUInt8: return load_value<std::uint8_t>(p, order);
      case PlyType::kInt16: return load_value<std::int16_t>(p, order);
      case PlyType::kUInt16: return load_value<std::uint16_t>(p, order);
      case PlyType::kInt32: return load_value<std::int32_t>(p, order);
      case PlyType::kUInt32: return load_value<std::uint32_t>(p, order);
      case PlyType::kFloat32:
      case PlyType::kFloat64:
        break;
    }
    throw Error("PLY list of floating-point values where integers are needed", r.where(at));
  }

  void skip_value(PlyType type) {
    if (ascii) {
      token();
    } else {
      take(ply_type_size(type));
    }
  }

  // A list's length, checked against what is left so a corrupt one cannot allocate.
  std::uint64_t list_length(const PlyProperty& p) {
    const std::uint64_t at = r.here();
    const std::int64_t n = read_int(p.count_type);
    const std::size_t left = r.data_.size() - r.pos_;
    const std::uint64_t min_bytes = ascii ? 1 : static_cast<std::uint64_t>(ply_type_size(p.type));
    if (n < 0 || static_cast<std::uint64_t>(n) > left / min_bytes) {
      throw Error("PLY list length " + std::to_string(n) + " of '" + p.name +
                      "' is negative or longer than the rest of the file",
                  r.where(at));
    }
    return static_cast<std::uint64_t>(n);
  }

  // The least bytes an instance of `e` can take, to bound its count.
  static std::uint64_t min_instance_bytes(const PlyElement& e, bool ascii) {
    std::uint64_t bytes = 0;
    for (const PlyProperty& p : e.properties) {
      // An ascii value is at least one character; a binary list at least its length field.
      bytes += ascii ? 1 : static_cast<std::uint64_t>(ply_type_size(p.is_list ? p.count_type : p.type));
    }
    return bytes;
  }

  void check_count(const PlyElement& e) {
    const std::uint64_t min_bytes = min_instance_bytes(e, ascii);
    const std::size_t left = r.data_.size() - r.pos_;
    if (min_bytes > 0 && e.count > left / min_bytes) {
      throw Error("PLY element '" + e.name + "' count " + std::to_string(e.count) +
                      " cannot fit in the " + std::to_string(left) + " bytes left",
                  r.where(r.here()));
    }
  }
};

PlyBodyReader::PlyBodyReader(const PlyHeader& header, std::string_view data, std::string name)
    : header_(header),
      data_(data),
      name_(std::move(name)),
      pos_(header.body_offset),
      line_(header.header_lines + 1) {}

std::string PlyBodyReader::where(std::uint64_t position) const {
  return header_.format == PlyFormat::kAscii ? at_line(name_, position) : at_byte(name_, position);
}

std::uint64_t PlyBodyReader::here() const {
  return header_.format == PlyFormat::kAscii ? line_ : pos_;
}

void PlyBodyReader::skip_element(const PlyElement& element) {
  if (element.properties.empty()) return;  // takes no bytes, whatever its count
  Cursor c{*this, header_.format == PlyFormat::kAscii,
           header_.format == PlyFormat::kBinaryBigEndian ? ByteOrder::kBig : ByteOrder::kLittle};
  c.check_count(element);
  for (std::uint64_t i = 0; i < element.count; ++i) {
    for (const PlyProperty& p : element.properties) {
      if (p.is_list) {
        const std::uint64_t n = c.list_length(p);
        for (std::uint64_t k = 0; k < n; ++k) c.skip_value(p.type);
      } else {
        c.skip_value(p.type);
      }
    }
  }
}

PlyColumns PlyBodyReader::read(int element, const std::vector<int>& scalars, int list) {
  assert(element >= next_element_ && element < static_cast<int>(header_.elements.size()));
  while (next_element_ < element) skip_element(header_.elements[static_cast<std::size_t>(next_element_++)]);
  ++next_element_;
  const PlyElement& e = header_.elements[static_cast<std::size_t>(element)];

  constexpr int kSkip = -1;
  constexpr int kList = -2;
  std::vector<int> role(e.properties.size(), kSkip);
  for (std::size_t k = 0; k < scalars.size(); ++k) {
    const PlyProperty& p = e.properties[static_cast<std::size_t>(scalars[k])];
    if (p.is_list) {
      throw Error("PLY property '" + p.name + "' is a list where a single value is expected",
                  where(here()));
    }
    role[static_cast<std::size_t>(scalars[k])] = static_cast<int>(k);
  }
  if (list >= 0) {
    const PlyProperty& p = e.properties[static_cast<std::size_t>(list)];
    if (!p.is_list) throw Error("PLY property '" + p.name + "' is not a list", where(here()));
    role[static_cast<std::size_t>(list)] = kList;
  }

  Cursor c{*this, header_.format == PlyFormat::kAscii,
           header_.format == PlyFormat::kBinaryBigEndian ? ByteOrder::kBig : ByteOrder::kLittle};
  PlyColumns out;
  if (e.properties.empty()) return out;
  c.check_count(e);
  const std::size_t count = static_cast<std::size_t>(e.count);
  out.scalars.assign(scalars.size(), std::vector<float>(count));
  out.position.resize(count);
  if (list >= 0) out.list_begin.reserve(count + 1);
  for (std::size_t i = 0; i < count; ++i) {
    out.position[i] = c.position();
    for (std::size_t j = 0; j < e.properties.size(); ++j) {
      const PlyProperty& p = e.properties[j];
      if (p.is_list) {
        const std::uint64_t n = c.list_length(p);
        if (role[j] == kList) {
          out.list_begin.push_back(out.list_values.size());
          for (std::uint64_t k = 0; k < n; ++k) out.list_values.push_back(c.read_int(p.type));
        } else {
          for (std::uint64_t k = 0; k < n; ++k) c.skip_value(p.type);
        }
      } else if (role[j] >= 0) {
        out.scalars[static_cast<std::size_t>(role[j])][i] = c.read_float(p.type);
      } else {
        c.skip_value(p.type);
      }
    }
  }
  if (list >= 0) out.list_begin.push_back(out.list_values.size());
  return out;
}

}  // namespace hs::io_detail
