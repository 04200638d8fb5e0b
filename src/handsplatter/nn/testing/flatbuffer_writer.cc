#include "handsplatter/nn/testing/flatbuffer_writer.h"

#include <algorithm>
#include <cassert>

namespace hs::nn::fbw {

namespace {

class Writer {
 public:
  std::vector<std::uint8_t> out;

  void align(std::size_t alignment) {
    while (out.size() % alignment != 0) out.push_back(0);
  }
  void put32(std::size_t at, std::uint32_t value) { std::memcpy(out.data() + at, &value, 4); }
  void put16(std::size_t at, std::uint16_t value) { std::memcpy(out.data() + at, &value, 2); }
  std::size_t append32(std::uint32_t value) {
    const std::size_t at = out.size();
    out.resize(at + 4);
    put32(at, value);
    return at;
  }
  void link(std::size_t slot, const Ref& child) {
    const std::size_t target = emit(*child);
    put32(slot, static_cast<std::uint32_t>(target - slot));
  }

  std::size_t emit(const Object& object) {
    switch (object.kind) {
      case Object::Kind::kScalars: {
        align(4);
        const std::size_t at = append32(object.count);
        out.insert(out.end(), object.bytes.begin(), object.bytes.end());
        return at;
      }
      case Object::Kind::kString: {
        align(4);
        const std::size_t at = append32(static_cast<std::uint32_t>(object.bytes.size()));
        out.insert(out.end(), object.bytes.begin(), object.bytes.end());
        out.push_back(0);
        return at;
      }
      case Object::Kind::kRefs: {
        align(4);
        const std::size_t at = append32(static_cast<std::uint32_t>(object.refs.size()));
        std::vector<std::size_t> slots;
        for (std::size_t i = 0; i < object.refs.size(); ++i) slots.push_back(append32(0));
        for (std::size_t i = 0; i < object.refs.size(); ++i) link(slots[i], object.refs[i]);
        return at;
      }
      case Object::Kind::kTable: return emit_table(object);
    }
    return 0;
  }

  std::size_t emit_table(const Object& object) {
    int slots = 0;
    for (const Field& f : object.fields) slots = std::max(slots, f.id + 1);
    // Layout inside the table: the soffset, then each field aligned to its own size.
    std::vector<std::uint16_t> offset_of(object.fields.size());
    std::size_t size = 4;
    for (std::size_t i = 0; i < object.fields.size(); ++i) {
      const std::size_t width = object.fields[i].child ? 4 : object.fields[i].bytes.size();
      size = (size + width - 1) / width * width;
      offset_of[i] = static_cast<std::uint16_t>(size);
      size += width;
    }
    align(2);
    const std::size_t vtable = out.size();
    out.resize(vtable + 4 + 2 * slots, 0);
    // Tables start 8-aligned relative to the buffer so 8-byte fields are naturally aligned.
    align(8);
    const std::size_t start = out.size();
    out.resize(start + size, 0);
    put16(vtable, static_cast<std::uint16_t>(4 + 2 * slots));
    put16(vtable + 2, static_cast<std::uint16_t>(size));
    put32(start, static_cast<std::uint32_t>(start - vtable));
    for (std::size_t i = 0; i < object.fields.size(); ++i) {
      const Field& f = object.fields[i];
      put16(vtable + 4 + 2 * f.id, offset_of[i]);
      if (!f.child) std::memcpy(out.data() + start + offset_of[i], f.bytes.data(), f.bytes.size());
    }
    for (std::size_t i = 0; i < object.fields.size(); ++i) {
      if (object.fields[i].child) link(start + offset_of[i], object.fields[i].child);
    }
    return start;
  }
};

}  // namespace

std::vector<std::uint8_t> serialise(const Ref& root, const std::string& identifier) {
  assert(identifier.size() == 4);
  Writer writer;
  writer.append32(0);
  // Byte by byte: GCC 12 misreads a 4-byte vector::insert here as out of bounds (-Warray-bounds).
  for (const char c : identifier) writer.out.push_back(static_cast<std::uint8_t>(c));
  writer.link(0, root);
  return std::move(writer.out);
}

}  // namespace hs::nn::fbw
