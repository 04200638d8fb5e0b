// libFuzzer harness for the JPEG completeness check: any bytes give an answer, never a read
// past the input.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "handsplatter/core/image.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hs::jpeg_is_complete(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
