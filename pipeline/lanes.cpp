#include "pipeline/lanes.hpp"

namespace rasterproof::pipeline {

bool avx2_available() {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  static const bool available = [] {
    __builtin_cpu_init();  // may run before the CPU model is set up (GCC's manual)
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return available;
#else
  return false;
#endif
}

}  // namespace rasterproof::pipeline
