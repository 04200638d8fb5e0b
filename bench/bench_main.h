// The main() of a bench tool: runs `run`, and reports an hs::Error (what: where) or any other
// exception on stderr under the tool's name with exit status 1.
#pragma once

#include <cstdio>
#include <exception>

#include "handsplatter/core/error.h"

namespace hs::bench {

template <typename Run>
int bench_main(const char* tool, Run&& run, int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const hs::Error& e) {
    std::fprintf(stderr, "%s: %s: %s\n", tool, e.what_part().c_str(), e.where().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tool, e.what());
  }
  return 1;
}

}  // namespace hs::bench
