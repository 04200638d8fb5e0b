#include "handsplatter/core/numeric.h"

#include <gtest/gtest.h>

namespace hs {
namespace {

TEST(Numeric, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(median({7}), 7);
  EXPECT_DOUBLE_EQ(median({5, 5, 1, 9}), 5);
}

}  // namespace
}  // namespace hs
