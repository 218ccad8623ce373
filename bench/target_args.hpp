// The bench tools' first two arguments, TARGET and PROFILE (envelope_width, envelope_probe): the
// target made by targets::make_target, and its own profile ("target") or one by name
// (oracles::profile_by_name, at the target's subpixel bits). On an error prints it as TOOL: ...
// and returns the exit code (3: no target, 2: unknown profile); 0 on success.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "oracles/profile.hpp"
#include "targets/target.hpp"

namespace rasterproof::bench {

inline int target_and_profile(const char* tool, const char* target, const char* profile,
                              std::unique_ptr<targets::Target>& t, oracles::PrecisionProfile& p) {
  std::string error;
  t = targets::make_target(target, pipeline::FaultSet{}, error);
  if (!t) {
    std::fprintf(stderr, "%s: %s\n", tool, error.c_str());
    return 3;
  }
  p = t->profile();
  if (std::string(profile) != "target" && !oracles::profile_by_name(profile, p.subpixel_bits, p)) {
    std::fprintf(stderr, "%s: unknown profile %s\n", tool, profile);
    return 2;
  }
  return 0;
}

}  // namespace rasterproof::bench
