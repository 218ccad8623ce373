// Row bands: how a large frame is split among threads, and the threads that render them.
//
// Implements: the number of bands of a render (band_count: RenderOptions::threads, 0 meaning the
// default, min(hardware threads, kMaxRenderThreads) for a framebuffer of at least
// kBandedMinPixels pixels and 1 below; never more bands than rows), band i of n (equal runs of
// whole rows, top to bottom, the last band taking the remainder), and for_each_band, which runs
// a function for every band, band 0 on the calling thread and each other band on a thread of its
// own (on the calling thread when no thread can be started), and rethrows the first band's
// exception (by band order) after all have finished. A band owns its pixels: every draw in scene
// order writes inside its band only, so the banded image equals the one-band image bit for bit
// (every fragment operation is per pixel; no state crosses pixels).
//
// Does not implement: tiles, work stealing or a thread pool (threads start per render).
#pragma once

#include <cstdint>
#include <functional>

#include "pipeline/raster.hpp"

namespace rasterproof::pipeline {

inline constexpr int kMaxRenderThreads = 8;
// 512 x 512: below this a frame takes about as long as starting a thread.
inline constexpr std::uint64_t kBandedMinPixels = std::uint64_t(1) << 18;

// threads: RenderOptions::threads (>= 0; 0 the default above).
int band_count(int threads, std::uint32_t width, std::uint32_t height);
PixelRect band_rect(int index, int count, std::uint32_t width, std::uint32_t height);
void for_each_band(int count, const std::function<void(int)>& fn);

}  // namespace rasterproof::pipeline
