// The lit colour of one instance (docs/oracles.md "Speed", the fast pass's Phong-lit pixels):
// shade_iv's steps in exact real arithmetic on inputs known to lie within a radius of a double,
// evaluated in doubles with midpoint-radius arithmetic, so the exact lit colour of every input
// within those radii lies within each output's radius of its double.
//
// Why it is one of shade_iv's values: shade_iv is an interval function that contains, for every
// point of its input intervals, the exact result (each operation's rounding widens outwards, and
// an exact operation is one admissible rounding). The light and material constants are taken at
// a point of their intervals (pick), the inputs are points of the caller's intervals, and the
// decisions shade_iv may leave open (N.L's sign with a specular term, the spot cone, a vector's
// zero length) must be decided by the radii, else the instance is not followed here (false).
//
// Radii: midrad.hpp; std::pow's error: 2^-49 relative (glibc's pow is within one ULP, 2^-52).
//
// Does not implement: shadow maps (a shadowed light is not followed), bump maps (the callers'
// draws have none).
#pragma once

#include <array>

#include "oracles/lighting.hpp"
#include "oracles/midrad.hpp"

namespace rasterproof::oracles {

// Unit vector of v (shade_iv's normalize); false where v's length may be 0 or is not finite.
bool normalize_point(const Mr3& v, Mr3& out);

// shade_iv at one instance: lit RGB clamped to [0, 1]; false where a decision is left open by
// the radii or a value is not finite.
bool shade_point(const LightingIv& m, const Mr3& P, const Mr3& N, const Mr3& ka, const Mr3& kd, Mr3& out);

}  // namespace rasterproof::oracles
