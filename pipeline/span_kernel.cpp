#include "pipeline/span_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

// The baseline form needs SSE2 (every x86-64 CPU); the AVX2 form GCC on x86-64 (its target
// pragma). Elsewhere every draw takes the staged path.
#if defined(__SSE2__)
#define RP_SPAN_KERNEL 1
#include <emmintrin.h>
#else
#define RP_SPAN_KERNEL 0
#endif
#if RP_SPAN_KERNEL && defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RP_SPAN_WIDE 1
#include <immintrin.h>
#else
#define RP_SPAN_WIDE 0
#endif

namespace rasterproof::pipeline {

#if RP_SPAN_KERNEL
namespace {

namespace span_baseline {
#define RP_LANES_AVX2 0
#include "pipeline/lanes.inc"
#include "pipeline/span_kernel.inc"
#undef RP_LANES_AVX2
}  // namespace span_baseline

#if RP_SPAN_WIDE
#pragma GCC push_options
#pragma GCC target("avx2")
namespace span_avx2 {
#define RP_LANES_AVX2 1
#include "pipeline/lanes.inc"
#include "pipeline/span_kernel.inc"
#undef RP_LANES_AVX2
}  // namespace span_avx2
#pragma GCC pop_options
#endif

}  // namespace
#endif

SpanKernel select_span_kernel(scene::Interpolation mode, const InterpolationState& interp, const FragmentState& frag,
                              bool shaded, bool binary32, Kernels path) {
#if RP_SPAN_KERNEL
  if (path == Kernels::off || shaded || binary32) return nullptr;
  if (frag.alpha_test || frag.stencil_test || frag.color_format != scene::ColorFormat::rgba8) return nullptr;
  const bool unorm_depth = frag.depth_format == scene::DepthFormat::d16 || frag.depth_format == scene::DepthFormat::d24;
  if (frag.depth_test && !unorm_depth) return nullptr;
  if (frag.depth_write && !frag.depth_test) return nullptr;  // resolve_draw writes only behind the test
#if RP_SPAN_WIDE
  if (path == Kernels::best && avx2_available())
    return span_avx2::pick(mode, frag.depth_test, interp.depth_clamp, frag.blend);
#endif
  return span_baseline::pick(mode, frag.depth_test, interp.depth_clamp, frag.blend);
#else
  (void)mode, (void)interp, (void)frag, (void)shaded, (void)binary32, (void)path;
  return nullptr;
#endif
}

}  // namespace rasterproof::pipeline
