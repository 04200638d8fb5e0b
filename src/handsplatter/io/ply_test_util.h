// Test-only: an independent, deliberately plain PLY writer, so tests can build files in any
// property order, type and format and check the readers against them.
#pragma once

#include <bit>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace hs::testing {

enum class TestPlyFormat { kAscii, kLittle, kBig };

struct TestPlyElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> scalars;  // (type, name), in file order
  std::vector<std::vector<double>> rows;                     // [count][scalars]
  // Optional trailing list property, e.g. list_type = {"uchar", "int"}, list_name "vertex_indices".
  std::pair<std::string, std::string> list_type;
  std::string list_name;
  std::vector<std::vector<std::int64_t>> lists;  // [count][n]
};

inline void put_binary(std::string& out, const std::string& type, double v, bool big) {
  char bytes[8];
  int size = 0;
  auto store = [&](auto x) {
    std::memcpy(bytes, &x, sizeof(x));
    size = sizeof(x);
  };
  // Integers wrap from the rounded value: a float outside the type's range (a test may store
  // any row as any type) must not be undefined behaviour.
  const auto whole = static_cast<std::int64_t>(std::llround(v));
  if (type == "float" || type == "float32") store(static_cast<float>(v));
  else if (type == "double" || type == "float64") store(v);
  else if (type == "uchar" || type == "uint8") store(static_cast<std::uint8_t>(whole));
  else if (type == "char" || type == "int8") store(static_cast<std::int8_t>(whole));
  else if (type == "short" || type == "int16") store(static_cast<std::int16_t>(whole));
  else if (type == "ushort" || type == "uint16") store(static_cast<std::uint16_t>(whole));
  else if (type == "int" || type == "int32") store(static_cast<std::int32_t>(whole));
  else if (type == "uint" || type == "uint32") store(static_cast<std::uint32_t>(whole));
  const bool swap = big == (std::endian::native == std::endian::little);
  for (int i = 0; swap && i < size / 2; ++i) std::swap(bytes[i], bytes[size - 1 - i]);
  out.append(bytes, static_cast<std::size_t>(size));
}

inline void put_ascii(std::ostringstream& out, const std::string& type, double v) {
  if (type == "float" || type == "float32") {
    out.precision(9);  // max_digits10 for float: reads back to the same float
    out << static_cast<float>(v);
  } else if (type == "double" || type == "float64") {
    out.precision(17);
    out << v;
  } else {
    out << static_cast<std::int64_t>(v);
  }
}

inline std::string make_test_ply(TestPlyFormat format, const std::vector<TestPlyElement>& elements,
                                 const std::vector<std::string>& comments = {}) {
  std::string out = "ply\nformat ";
  out += format == TestPlyFormat::kAscii    ? "ascii"
         : format == TestPlyFormat::kLittle ? "binary_little_endian"
                                            : "binary_big_endian";
  out += " 1.0\n";
  for (const auto& c : comments) out += "comment " + c + "\n";
  for (const auto& e : elements) {
    out += "element " + e.name + " " + std::to_string(e.rows.size()) + "\n";
    for (const auto& [type, name] : e.scalars) out += "property " + type + " " + name + "\n";
    if (!e.list_name.empty()) {
      out += "property list " + e.list_type.first + " " + e.list_type.second + " " + e.list_name + "\n";
    }
  }
  out += "end_header\n";
  for (const auto& e : elements) {
    for (std::size_t i = 0; i < e.rows.size(); ++i) {
      if (format == TestPlyFormat::kAscii) {
        std::ostringstream line;
        for (std::size_t j = 0; j < e.scalars.size(); ++j) {
          if (j) line << ' ';
          put_ascii(line, e.scalars[j].first, e.rows[i][j]);
        }
        if (!e.list_name.empty()) {
          line << (e.scalars.empty() ? "" : " ") << e.lists[i].size();
          for (auto v : e.lists[i]) line << ' ' << v;
        }
        out += line.str() + "\n";
      } else {
        const bool big = format == TestPlyFormat::kBig;
        for (std::size_t j = 0; j < e.scalars.size(); ++j) put_binary(out, e.scalars[j].first, e.rows[i][j], big);
        if (!e.list_name.empty()) {
          put_binary(out, e.list_type.first, static_cast<double>(e.lists[i].size()), big);
          for (auto v : e.lists[i]) put_binary(out, e.list_type.second, static_cast<double>(v), big);
        }
      }
    }
  }
  return out;
}

}  // namespace hs::testing
