// Small numeric helpers more than one module needs.
#pragma once

#include <vector>

namespace hs {

// The median of `values`: the middle one, or the mean of the middle two for an even count.
// `values` must not be empty.
double median(std::vector<double> values);

}  // namespace hs
