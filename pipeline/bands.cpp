#include "pipeline/bands.hpp"

#include <algorithm>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace rasterproof::pipeline {

int band_count(int threads, std::uint32_t width, std::uint32_t height) {
  int n = threads;
  if (n == 0) {
    if (std::uint64_t(width) * height < kBandedMinPixels) return 1;
    n = std::clamp(int(std::thread::hardware_concurrency()), 1, kMaxRenderThreads);
  }
  return int(std::clamp<std::int64_t>(std::min<std::int64_t>(n, height), 1, kMaxRenderThreads));
}

PixelRect band_rect(int index, int count, std::uint32_t width, std::uint32_t height) {
  const std::int64_t rows = std::int64_t(height) / count;
  const std::int32_t y0 = std::int32_t(rows * index);
  const std::int32_t y1 = index + 1 == count ? std::int32_t(height) : std::int32_t(rows * (index + 1));
  return {0, y0, std::int32_t(width), y1};
}

void for_each_band(int count, const std::function<void(int)>& fn) {
  std::vector<std::exception_ptr> errors(std::size_t(std::max(count, 1)));
  const auto run = [&](int i) {
    try {
      fn(i);
    } catch (...) {
      errors[std::size_t(i)] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (int i = 1; i < count; ++i) {
    try {
      threads.emplace_back(run, i);
    } catch (const std::system_error&) {  // no thread to be had: the band runs here
      run(i);
    }
  }
  run(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace rasterproof::pipeline
