// Shading stage: lights, reflection models, shading models (the seeds' lighting equations).
//
// Implements (docs/scene-format.md, docs/scene-format.md "lights"), per colour channel, in double:
//   I = k_a * I_a + sum over lights of f_att * spot * I_p * (k_d * max(N.L, 0) + k_s * S)
// with I_a the sum of the ambient lights (ambient applied once), L the unit vector towards the
// light (directional: L = -direction; point, spot: towards `position`), f_att =
// min(1, 1/(c1 + c2 d + c3 d^2)) when the light has attenuation (else 1), spot = max(-L.D, 0)^e
// inside the cone (-L.D >= cos cutoff), 0 outside (1 for non-spot lights), and the specular term
// S = max(R.V, 0)^n with R = 2N(N.L) - L (Phong) or S = max(N.H, 0)^n with H = normalize(L + V)
// (Blinn-Phong), only where N.L > 0, none for Lambert. V is the unit vector towards the eye; a
// scene without a camera has a non-local viewer, V = (0, 0, 1). A vertex colour replaces k_a and
// k_d (the seeds' O_d). The result is clamped to [0, 1] per channel (fixed-function lighting);
// alpha = material alpha * vertex alpha.
// Shading models (who evaluates it): unlit (nobody: the vertex colour), flat (once per primitive,
// at the provoking vertex, with its normal or the face normal), Gouraud (per vertex, colour
// interpolated), Phong (per fragment, from the interpolated position and renormalised normal).
// Normals: object draws transform them by the normal matrix (the inverse transpose of model's
// 3x3); clip draws carry world-space normals. "normals": "average" gives each vertex the
// normalised sum N = N1 + N2 + ... of the unit normals of the faces that use it.
// Faults (resolved into LightingModel, not tested per fragment): blinn-unnormalized-h (H = L+V
// not normalised), specular-no-ndotl-guard (specular also where N.L <= 0),
// attenuation-ignored (f_att = 1), spot-exponent-ignored (spot = 1 inside the cone),
// normal-matrix-is-model (normals by model's 3x3 itself), phong-as-gouraud (render.cpp).
//
// Does not implement: two-sided lighting, emission, light colours per term (one I_p per light),
// the shadow compare itself (pipeline/shader.hpp: the visibility arrives here), the half-vector of a non-local viewer
// in eye space (lighting is in world space).
#pragma once

#include <array>
#include <vector>

#include "scene/scene.hpp"

namespace rasterproof::pipeline {

using Vec3d = std::array<double, 3>;
using Mat3d = std::array<std::array<double, 3>, 3>;

// One light, resolved for evaluation.
struct ResolvedLight {
  scene::LightType type = scene::LightType::point;
  Vec3d color{1, 1, 1};
  Vec3d position{0, 0, 0};
  Vec3d to_light{0, 0, 1};   // directional: L (unit, -direction)
  Vec3d spot_dir{0, 0, -1};  // spot: D (unit)
  bool attenuated = false;
  double c1 = 1, c2 = 0, c3 = 0;
  double exponent = 0;
  double cos_cutoff = -1;  // -1: no cone
  bool shadowed = false;   // a shadow map's light: its terms times the fragment's visibility
};

struct LightingModel {
  scene::Reflection reflection = scene::Reflection::lambert;
  Vec3d ambient_light{0, 0, 0};       // sum of the ambient lights' colours
  std::vector<ResolvedLight> lights;  // directional, point, spot
  scene::Material material;
  bool specular = false;      // k_s != 0 and a reflection with a specular term
  bool local_viewer = false;  // V = normalize(eye - P); else V = (0, 0, 1)
  Vec3d eye{0, 0, 0};
  // faults
  bool normalize_h = true;
  bool ndotl_guard = true;
};

struct LightingFaults {
  bool blinn_unnormalized_h = false;
  bool specular_no_ndotl_guard = false;
  bool attenuation_ignored = false;
  bool spot_exponent_ignored = false;
};

// The scene's eye in world space (the camera's look-at eye, or the point its view matrix sends to
// the origin); false without a camera.
bool scene_eye(const scene::Scene& s, Vec3d& eye);

// Resolves the scene's lights, the draw's material and the eye (camera) for one draw.
LightingModel make_lighting_model(const scene::Scene& s, const scene::Shading& sh, const LightingFaults& faults = {});

// Lit colour (RGB, clamped to [0, 1]) at world position P with unit normal N; base_ambient and
// base_diffuse are k_a and k_d (the material's, or the vertex colour's RGB); `visibility` scales
// the shadowed light's terms (a shadow map's compare: 1 lit, 0 in shadow).
std::array<double, 3> shade(const LightingModel& m, const Vec3d& P, const Vec3d& N, const Vec3d& base_ambient,
                            const Vec3d& base_diffuse, double visibility = 1);
// A specular power x^n as an interval [lo, hi] that holds std::pow(x, n) (lo == hi: that
// value, std::pow's): for an integer n in 2..1024 and x in (0, 1), binary powering in double
// and a relative bound (shade.cpp); else std::pow itself.
struct PowerBounds {
  double lo = 0, hi = 0;
};
PowerBounds specular_power_bounds(double x, double n);

// float(shade(...)) per channel, the same floats, faster: an integer specular power x^n (x in
// (0, 1), n in 2..1024) is bracketed by binary powering (a relative error bound that holds
// std::pow within 4 ULP) instead of calling std::pow; where the colour at both ends of the
// bracket rounds to the same non-zero float, that is the float of std::pow's colour (every step
// is monotone in the power), else shade() runs with std::pow.
std::array<float, 3> shade_float(const LightingModel& m, const Vec3d& P, const Vec3d& N, const Vec3d& base_ambient,
                                 const Vec3d& base_diffuse, double visibility = 1);

// The normal matrix of a model matrix: inverse transpose of its upper-left 3x3 (identity when
// singular: such a model flattens the mesh and has no normal direction to preserve).
Mat3d normal_matrix(const scene::Mat4& model);
Mat3d upper3x3(const scene::Mat4& model);
Vec3d transform(const Mat3d& m, const Vec3d& v);
Vec3d normalize(const Vec3d& v);  // zero stays zero
double dot(const Vec3d& a, const Vec3d& b);
Vec3d cross(const Vec3d& a, const Vec3d& b);

// Averaged vertex normals of a triangle draw: for each vertex the normalised sum of the normals
// (unit face normals) of the triangles that reference it; `positions` are the
// positions the normals are computed in (object space for object draws).
std::vector<Vec3d> average_normals(const std::vector<Vec3d>& positions,
                                   const std::vector<std::array<std::uint32_t, 3>>& triangles);

}  // namespace rasterproof::pipeline
