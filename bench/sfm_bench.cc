// Our exact SIFT matcher (sfm/sift_matching.h) on one image pair at `measure`'s feature cap
// (2048 a photo), plain and guided; a capture matches 120 pairs (24 photos, 5 neighbours).
// Random SIFT-like descriptors: the cost depends on the counts, not the content.
#include <benchmark/benchmark.h>

#include <random>

#include "handsplatter/sfm/sift_matching.h"

namespace {

hs::SiftDescriptors descriptors(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(0, 60);
  hs::SiftDescriptors d(n, 128);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 128; ++k) d(i, k) = static_cast<std::uint8_t>(value(rng));
  }
  return d;
}

void BM_MatchPair(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto a = descriptors(n, 1), b = descriptors(n, 2);
  for (auto _ : state) benchmark::DoNotOptimize(hs::match_sift(a, b, {}));
}
BENCHMARK(BM_MatchPair)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond);

void BM_MatchPairGuided(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto a = descriptors(n, 1), b = descriptors(n, 2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(0, 960), y(0, 720);
  std::vector<Eigen::Vector2d> pa(n), pb(n);
  for (int i = 0; i < n; ++i) pa[i] = {x(rng), y(rng)}, pb[i] = {x(rng), y(rng)};
  Eigen::Matrix3d F;
  F << 0, 0, 0, 0, 0, -1, 0, 1, 0;  // a sideways step: rows are the epipolar lines
  for (auto _ : state) benchmark::DoNotOptimize(hs::match_sift_guided(a, b, pa, pb, F, 4.0, {}));
}
BENCHMARK(BM_MatchPairGuided)->Arg(2048)->Unit(benchmark::kMillisecond);

}  // namespace
