// libFuzzer harness for truth/landmarks2d.json, and the same bytes as truth/joints3d.json and as
// view_poses.json: any bytes give the views or the joints or an hs::Error, never a crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "handsplatter/core/error.h"
#include "handsplatter/synth/capture.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    hs::parse_true_landmarks(text, "fuzz");
  } catch (const hs::Error&) {
  }
  try {
    hs::parse_true_joints(text, text, "fuzz");
  } catch (const hs::Error&) {
  }
  return 0;
}
