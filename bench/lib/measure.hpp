// Timing for `rasterproof bench`: the median wall time of repeated runs of one piece of work.
//
// One warm-up run, then runs until `budget_s` has passed (at least `min_runs`); the figure is
// the median run, in milliseconds. Wall time (steady_clock), so work spread over threads (a
// multithreaded lavapipe) is timed as a user feels it; every figure a section compares comes
// from the same process, one after the other, on the same machine.
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace rasterproof::bench {

struct Budget {
  double seconds = 0.25;  // per measurement
  int min_runs = 3;
};

// The median of `v` (the upper one of an even count); 0 when empty.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  return v[v.size() / 2];
}

template <class F>
double median_ms(F&& work, const Budget& b) {
  using clock = std::chrono::steady_clock;
  work();  // warm-up: caches, lazily built state
  std::vector<double> ms;
  const auto start = clock::now();
  while (int(ms.size()) < b.min_runs || std::chrono::duration<double>(clock::now() - start).count() < b.seconds) {
    const auto t0 = clock::now();
    work();
    ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
    if (ms.size() >= 10000) break;
  }
  return median(std::move(ms));
}

}  // namespace rasterproof::bench
