// The programmable stages of one draw: per-vertex shading outputs and the fragment "shader".
//
// Implements the glue between the scene's `shading` / `texture` blocks and the fixed stages:
// - the varying layout (slots of ClipVertex::varyings): 0..3 colour (the vertex colour, or the
//   Gouraud-lit colour), then, only when the draw needs them, the world position (3) and world
//   normal (3) for flat and Phong lighting, and the texture input: (s, t) for the `uv` projector
//   or the object-space position / normal (3) that another projector maps per fragment;
// - shade_vertices: world positions (object draws: model * position; clip draws:
//   world_position), normals (normal matrix of model, or the given world normals, or averaged
//   face normals), Gouraud lighting per vertex (pipeline/shade.hpp);
// - the fragment function, picked once per draw from the features it uses (a template per
//   combination of lighting model and texturing): unlit colour, flat lighting once per primitive
//   (the provoking vertex's outputs with its normal, or the face normal of the primitive), Phong
//   lighting per fragment (interpolated position and renormalised normal), then texturing:
//   projector, LOD from 2x2-quad derivatives, sampling (pipeline/texture.hpp), texture function;
//   a bump map tilts the Phong normal first (bump_normal: docs/pipeline.md "Bump maps"), and a
//   shadow map's compare decides whether one light counts (shadow_visibility: docs/pipeline.md
//   "Shadow maps").
// Derivatives come from the quad a fragment belongs to (pixels (2i, 2j) .. (2i+1, 2j+1)), as a
// GPU's fine derivatives: d/dx = f(x0 + 1, y) - f(x0, y) on the fragment's row, d/dy likewise on
// its column, with f the draw's interpolation evaluated at those pixel centres from the
// primitive's barycentric gradients (helper invocations need not be covered). Lines and points
// have no derivatives (zero: the texture is magnified).
// Faults resolved here: phong-as-gouraud, normal-matrix-is-model and the lighting and sampler
// faults of shade.hpp and texture.hpp, cube-face-swap, reflection-face-normal, bump-uphill,
// shadow-bias-sign.
//
// Does not implement: derivatives across primitives, coarse derivatives, helper invocations
// that run texturing for pixels outside the primitive (their attributes are extrapolated).
#pragma once

#include <memory>

#include "pipeline/faults.hpp"
#include "pipeline/interpolate.hpp"
#include "pipeline/lanes.hpp"
#include "pipeline/shade.hpp"
#include "pipeline/texture.hpp"
#include "pipeline/vertex.hpp"
#include "scene/scene.hpp"
#include "scene/texture.hpp"

namespace rasterproof::pipeline {

enum class LitModel { none, flat, gouraud, phong };

struct DrawShader;
using FragmentShaderFn = void (*)(const DrawShader&, const PrimitiveAttributes&, FragmentBatch&);

struct DrawShader {
  bool active = false;  // false: the fragment colour is the interpolated vertex colour
  LitModel lit = LitModel::none;
  scene::NormalSource normals = scene::NormalSource::given;
  bool vertex_color = false;  // the vertex colour replaces the material's k_a and k_d
  bool normal_matrix_is_model = false;
  LightingModel lighting;
  // texturing
  bool textured = false;
  std::shared_ptr<const scene::TextureImage> image;
  SamplerState sampler;
  ProjectorState projector;
  // The projector's input is the reflection vector (an environment map): R = 2 (N.V) N - V of
  // the fragment's world normal and view direction, V = normalize(eye - P) with a camera, else
  // (0, 0, 1); with the fault reflection-face-normal, N is the triangle's face normal.
  bool reflection = false, reflection_face_normal = false, local_viewer = false;
  Vec3d eye{0, 0, 0};
  scene::TextureFunction function = scene::TextureFunction::modulate;
  // A bump map (Phong lighting): the fragment's unit normal N tilts to
  // normalize(N - scale (ds T + dt B)), T the renormalised tangent varying, B = cross(N, T), ds and
  // dt half the differences of the height (red, level 0) one texel step (`bump_step`, float)
  // either side of the fragment's uv; the fault bump-uphill adds the term.
  bool bumped = false, bump_uphill = false;
  std::shared_ptr<const scene::TextureImage> bump_image;
  SamplerState bump_sampler;
  double bump_scale = 0;
  std::array<double, 2> bump_step{0, 0};
  int tangent_slot = -1, uv_slot = -1;
  // A shadow map (Phong lighting): c = shadow_matrix * (P, 1) of the fragment's world position,
  // (s, t, z) = c.xyz / c.w; the shadowed light (LightingModel::lights' `shadowed`) counts where
  // z - bias <= the red channel of `shadow_image` sampled at (s, t), level 0 (shadow_visibility);
  // the fault shadow-bias-sign adds the bias.
  bool shadowed = false;
  std::shared_ptr<const scene::TextureImage> shadow_image;
  SamplerState shadow_sampler;
  Mat4d shadow_matrix{};
  double shadow_bias = 0;
  scene::Interpolation interpolation = scene::Interpolation::perspective;
  int subpixel_bits = 8;
  // varying layout
  int world_slot = -1, normal_slot = -1, tex_slot = -1, tex_components = 0;
  int varying_count = 4;
  FragmentShaderFn fragment = nullptr;
};

// The sampler faults of a fault set (texture.hpp), for every sampler a draw uses.
SamplerFaults sampler_faults(const FaultSet& faults);

// Resolves the draw's shading and texturing (faults applied). Throws scene::TextureError when a
// texture cannot be built (e.g. its file is unreadable).
// `kernels`: the form of the lane kernel for Phong-lit, untextured draws (phong_kernel.hpp; off:
// the scalar fragment function).
DrawShader make_draw_shader(const scene::Scene& s, const scene::Draw& d, const FaultSet& faults,
                            scene::Interpolation mode, int subpixel_bits, Kernels kernels = Kernels::best);

// The colour of a Phong-lit, untextured fragment from its varyings (the normal: the normal
// varyings renormalised, or `face_normal` where the draw has none): the lit colour as floats,
// shade_float's, and the material's alpha times the vertex alpha.
void phong_fragment_color(const DrawShader& sh, const float* varyings, const double* face_normal, float color[4]);

// A bump map's tilted unit normal of a fragment with unit normal N and varyings `v`.
Vec3d bump_normal(const DrawShader& sh, const float* v, const Vec3d& N);

// A shadow map's visibility of world position P: 1 lit, 0 in shadow.
double shadow_visibility(const DrawShader& sh, const Vec3d& P);

// Fills the varyings past the colour, and the Gouraud colour, of every vertex.
void shade_vertices(const DrawShader& sh, const scene::Draw& d, VertexOutput& vo);

// The face normal (unit, world space) of a triangle from its vertices' world-position varyings.
Vec3d face_normal(const DrawShader& sh, const ClipVertex& a, const ClipVertex& b, const ClipVertex& c);

}  // namespace rasterproof::pipeline
