#include "pipeline/phong_kernel.hpp"

#include <algorithm>
#include <cmath>

// The baseline form needs SSE2 (every x86-64 CPU); the AVX2 form GCC on x86-64 (its target
// pragma). Elsewhere the scalar fragment function runs.
#if defined(__SSE2__)
#define RP_PHONG_KERNEL 1
#include <emmintrin.h>
#else
#define RP_PHONG_KERNEL 0
#endif
#if RP_PHONG_KERNEL && defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RP_PHONG_WIDE 1
#include <immintrin.h>
#else
#define RP_PHONG_WIDE 0
#endif

namespace rasterproof::pipeline {

#if RP_PHONG_KERNEL
namespace {

namespace phong_baseline {
#define RP_LANES_AVX2 0
#include "pipeline/lanes.inc"
#include "pipeline/phong_kernel.inc"
#undef RP_LANES_AVX2
}  // namespace phong_baseline

#if RP_PHONG_WIDE
#pragma GCC push_options
#pragma GCC target("avx2")
namespace phong_avx2 {
#define RP_LANES_AVX2 1
#include "pipeline/lanes.inc"
#include "pipeline/phong_kernel.inc"
#undef RP_LANES_AVX2
}  // namespace phong_avx2
#pragma GCC pop_options
#endif

}  // namespace
#endif

FragmentShaderFn select_phong_kernel(Kernels kernels) {
#if RP_PHONG_KERNEL
  if (kernels == Kernels::off) return nullptr;
#if RP_PHONG_WIDE
  if (kernels == Kernels::best && avx2_available()) return phong_avx2::phong_fragments;
#endif
  return phong_baseline::phong_fragments;
#else
  (void)kernels;
  return nullptr;
#endif
}

}  // namespace rasterproof::pipeline
