// Lighting oracle: the lit colour of a fragment as an interval, for every admissible evaluation.
//
// Implements (docs/oracles.md; the reference's semantics: docs/pipeline.md "Shading",
// pipeline/shade.hpp): ambient, Lambert, Phong, Blinn-Phong, attenuation, spot, the lit colour
// clamped to [0, 1], V towards the camera eye (or (0, 0, 1) without a camera), alpha = material
// alpha * vertex alpha, a vertex colour replacing k_a and k_d. Every operation is an interval
// operation widened by the precision the evaluation is allowed (ShaderPrecision):
// - spec profile: a shader in fp32 (appendices/spirvenv.adoc §Precision and Operation of SPIR-V
//   Instructions, docs/spec-rules.md §9): OpFAdd/OpFSub/OpFMul correctly rounded with either neighbour
//   (1 ULP); OpFDiv 2.5 ULP; inversesqrt 2 ULP; sqrt inherited from 1/inversesqrt;
//   normalize inherited from x * inversesqrt(dot(x, x)); pow inherited from exp2(y log2 x) with
//   log2 3 ULP (absolute 2^-21 inside [0.5, 2]) and exp2 3 + 2|x| ULP; max/min/clamp exact;
//   denormals may flush (2^-126 absolute); the light constants (cos of the cut-off) are the
//   application's floats (2^-24 relative).
// - reference profile: double arithmetic (2^-52 relative per operation, std::pow within 2 ULP),
//   on float varyings.
// Shading models: flat (lit once, at the provoking vertex, its normal or the face normal from
// the world positions), Gouraud (lit per vertex, then interpolated: vertex_setup.cpp puts the lit
// colours in the vertices), Phong (interpolated world position and normal at the exact sample
// barycentrics, renormalised, then lit: envelope.cpp).
// Inputs per vertex (vertex_inputs): world position (object draws model * p in double, rounded
// to float; clip draws their world_position) and unit normal (the normal matrix, the given
// world normals or averaged face normals; computed in double here, widened by the profile's
// transform error and rounded to float).
//
// Does not implement: texturing (texture-address oracle), two-sided lighting.
#pragma once

#include <array>
#include <vector>

#include "oracles/displacement.hpp"
#include "oracles/interval.hpp"
#include "oracles/profile.hpp"
#include "scene/scene.hpp"

namespace rasterproof::oracles {

using Iv3 = std::array<Iv, 3>;

struct ShaderPrecision {
  double ulp = 0x1p-23;              // relative spacing of the arithmetic's format at 1 (fp32: 2^-23)
  double op_ulps = 1;                // correctly rounded add/sub/mul, either neighbour
  double div_ulps = 2.5;             // OpFDiv
  double rsqrt_ulps = 2;             // inversesqrt
  double flush = 0x1p-126;           // denormal flush, absolute
  double constant_rel = 0x1p-24;     // application constants rounded to float
  bool fp32_pow = true;              // pow inherited from exp2(y log2 x) (else a 2-ULP pow)
  bool zero_normal_is_zero = false;  // normalize(0) = 0 (reference); else undefined
};
ShaderPrecision shader_precision(const PrecisionProfile& p);

struct LightIv {
  scene::LightType type = scene::LightType::point;
  Iv3 color, position, to_light, spot_dir;
  bool attenuated = false;
  Iv c1 = Iv(1), c2 = Iv(0), c3 = Iv(0);
  double exponent = 0;
  Iv cos_cutoff = Iv(-2);  // < -1: no cone
  bool shadowed = false;   // a shadow map's light: its terms times the fragment's visibility
};

struct LightingIv {
  scene::Reflection reflection = scene::Reflection::lambert;
  Iv3 ambient_light{Iv(0), Iv(0), Iv(0)};
  std::vector<LightIv> lights;
  scene::Material material;
  bool specular = false;
  bool local_viewer = false;
  Iv3 eye{Iv(0), Iv(0), Iv(0)};
};

LightingIv make_lighting_iv(const scene::Scene& s, const scene::Shading& sh, const ShaderPrecision& pr);

// Lit RGB (clamped to [0, 1]) at world position P with unit normal N (callers normalise),
// k_a / k_d per channel; `visibility` scales the shadowed light's terms (shadow.hpp).
Iv3 shade_iv(const LightingIv& m, const Iv3& P, const Iv3& N, const Iv3& ka, const Iv3& kd, const ShaderPrecision& pr,
             Iv visibility = Iv(1));

// Unit vector (x * inversesqrt(dot(x, x))) with the profile's precision.
Iv3 normalize_iv(const Iv3& v, const ShaderPrecision& pr);

// The scene's eye in world space (the camera's; an application constant computed in double):
// false without a camera.
bool eye_iv(const scene::Scene& s, Iv3& eye);

// An environment map's lookup direction: the reflection vector R = 2 (N.V) N - V of the view
// direction V = normalize(eye - P) (`local_viewer`; else (0, 0, 1), lighting's viewer) about the
// renormalised normal N = normalize(n), each operation with the shader's precision.
Iv3 reflection_iv(const Iv3& P, const Iv3& n, bool local_viewer, const Iv3& eye, const ShaderPrecision& pr);

// A bump map's tilted normal (docs/pipeline.md "Bump maps"): normalize(N - scale (hs Tn + ht B))
// with Tn = normalize(T), B = cross(N, Tn), hs = (h[0] - h[1]) / 2, ht = (h[2] - h[3]) / 2 (the
// heights at s + step, s - step, t + step, t - step), each operation with the shader's precision;
Iv3 bump_normal_iv(const Iv3& N, const Iv3& T, const std::array<Iv, 4>& h, double scale, const ShaderPrecision& pr);

// Whether a lit draw's vertices carry normals (given or averaged); else its primitives are lit
// with their face normals.
bool has_vertex_normals(const scene::Draw& d);

// A per-vertex quantity as a float varying holds it: `v` and its rounding to float (to nearest
// for the reference, either neighbour otherwise), hulled (non-finite values stay as they are).
Iv float_varying(Iv v, bool reference);

// The unit vector of v in double (0 for a zero or non-finite length).
std::array<double, 3> dnormalize(const std::array<double, 3>& v);

// One shader addition a + b, correctly rounded with either neighbour (the profile's precision);
// likewise a subtraction and a multiplication; a division within div_ulps.
Iv shader_add(Iv a, Iv b, const ShaderPrecision& pr);
Iv shader_sub(Iv a, Iv b, const ShaderPrecision& pr);
Iv shader_mul(Iv a, Iv b, const ShaderPrecision& pr);
Iv shader_div(Iv a, Iv b, const ShaderPrecision& pr);

// Per-vertex world positions (0..2) and unit normals (3..5) of a shaded draw, as the draw's
// varyings hold them (float).
// `moved`: a displacement map's object positions (displacement.hpp; empty: the draw's own), whose
// boxes widen the world positions.
std::vector<std::array<Iv, 6>> vertex_inputs(const scene::Draw& d, const PrecisionProfile& p,
                                             const ObjectPositions& moved = {});

}  // namespace rasterproof::oracles
