// Lane kernels: the pipeline's hot loops written once over "lanes" (several pixels' or
// fragments' doubles in one vector register) and compiled twice, for the x86-64 baseline (SSE2,
// two lanes) and, with GCC, for AVX2 (four lanes; no "fma" target, so no multiply-add is ever
// contracted). Each lane computes the IEEE double operations of the scalar code it stands for,
// in the same order, so every form gives the same images (tests compare them with
// RenderOptions::kernels off).
//
// Implements: the choice of form (Kernels), whether the CPU runs AVX2. The lane operations
// themselves are pipeline/lanes.inc; the kernels span_kernel.hpp (unlit triangles' covered
// runs) and phong_kernel.hpp (Phong-lit fragments).
// Does not implement: AVX-512 forms, other architectures' vectors (they run the scalar code).
#pragma once

#include <cstdint>

namespace rasterproof::pipeline {

enum class Kernels : std::uint8_t {
  off,       // the scalar code alone (batches through the staged fragment program)
  baseline,  // the lane kernels' x86-64 baseline (SSE2) form
  best,      // the widest form the CPU runs (AVX2 where it has it)
};

// Whether the CPU runs the AVX2 form (what `best` picks).
bool avx2_available();

}  // namespace rasterproof::pipeline
