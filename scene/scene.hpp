// rasterproof scene model, version 1.
//
// Implements: the plain-data description of one rendering (docs/scene-format.md): framebuffer, viewport,
// scissor, camera, lights, materials, textures, samplers, passes and draws with every pipeline
// state block the reference pipeline, the oracles and the targets consume. No behaviour lives here
// (but height_map_binding and texel_step, two one-line derivations):
// a test builds a Scene in a few lines, a report prints one.
//
// Does not implement: parsing (scene/json.hpp), semantic validation (scene/validate.hpp),
// texel generation (scene/texture.hpp), the derived feature set (scene/features.hpp), the
// unrolling of passes (scene/passes.hpp).
//
// Conventions (Vulkan's): clip z in [0, w]; framebuffer origin top-left, y down; pixel centres at
// +0.5; provoking vertex first unless stated; compare ops and blend factors by Vulkan's names.
// Every number is an IEEE binary32 `float` exactly as the target receives it; the oracles start
// from that float's exact rational value. Matrices are row-major: m[row][col], applied to column
// vectors (p' = M * p).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace rasterproof::scene {

inline constexpr int kFormatVersion = 1;

// Limits checked by validation (bad input gets an error, never an allocation failure).
inline constexpr std::uint32_t kMaxFramebufferDim = 16384;    // per axis, pixels
inline constexpr std::uint32_t kMaxTextureDim = 16384;        // per axis, texels
inline constexpr std::uint64_t kMaxTextureTexels = 1u << 26;  // all levels of one texture
inline constexpr std::size_t kMaxVerticesPerDraw = 1u << 22;
inline constexpr std::size_t kMaxIndicesPerDraw = 1u << 24;
inline constexpr std::size_t kMaxDraws = 1u << 16;
inline constexpr std::size_t kMaxPasses = 16;
inline constexpr std::size_t kMaxLights = 64;
inline constexpr int kMaxJsonDepth = 64;                   // nesting levels of arrays/objects
inline constexpr std::size_t kMaxSceneBytes = 256u << 20;  // 256 MiB of JSON text

using Vec2 = std::array<float, 2>;
using Vec3 = std::array<float, 3>;
using Vec4 = std::array<float, 4>;
using Mat4 = std::array<std::array<float, 4>, 4>;  // row-major: m[row][col]

inline constexpr Mat4 kIdentity = {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};

// ---- enums (JSON spelling = the enumerator's name, see scene/enums.hpp) ----
enum class ColorFormat : std::uint8_t { rgba8, rgba32f };
enum class DepthFormat : std::uint8_t { none, d16, d24, d32f };
enum class Topology : std::uint8_t { point_list, line_list, line_strip, triangle_list, triangle_strip, triangle_fan };
enum class Space : std::uint8_t { clip, object };
enum class CompareOp : std::uint8_t { never, less, equal, less_or_equal, greater, not_equal, greater_or_equal, always };
enum class StencilOp : std::uint8_t {
  keep,
  zero,
  replace,
  increment_and_clamp,
  decrement_and_clamp,
  invert,
  increment_and_wrap,
  decrement_and_wrap
};
enum class BlendFactor : std::uint8_t {
  zero,
  one,
  src_color,
  one_minus_src_color,
  dst_color,
  one_minus_dst_color,
  src_alpha,
  one_minus_src_alpha,
  dst_alpha,
  one_minus_dst_alpha,
  constant_color,
  one_minus_constant_color,
  constant_alpha,
  one_minus_constant_alpha,
  src_alpha_saturate
};
enum class BlendOp : std::uint8_t { add, subtract, reverse_subtract, min, max };
enum class CullMode : std::uint8_t { none, front, back, front_and_back };
enum class FrontFace : std::uint8_t { ccw, cw };
enum class PolygonMode : std::uint8_t { fill, line, point };
enum class ProvokingVertex : std::uint8_t { first, last };
// Interpolation of vertex outputs (SPIR-V decorations): none = perspective, NoPerspective, Flat.
enum class Interpolation : std::uint8_t { perspective, noperspective, flat };
enum class LightType : std::uint8_t { ambient, directional, point, spot };
enum class ShadingModel : std::uint8_t { unlit, flat, gouraud, phong };
enum class Reflection : std::uint8_t { lambert, phong, blinn_phong };
// Where vertex normals come from when shading: the `normal` attribute, or the average of the
// adjacent face normals (N = N1 + N2 + ..., normalised), as the seeds describe for Gouraud.
enum class NormalSource : std::uint8_t { given, average };
enum class TextureFormat : std::uint8_t { rgba8, rgba32f };
enum class AddressMode : std::uint8_t { repeat, mirrored_repeat, clamp_to_edge, clamp_to_border, mirror_clamp_to_edge };
enum class Filter : std::uint8_t { nearest, linear };
enum class MipMode : std::uint8_t { none, nearest, linear };
enum class TextureFunction : std::uint8_t { replace, modulate, decal, add };
enum class ProjectorType : std::uint8_t { uv, planar, cylindrical, spherical, cube, sphere_map };
enum class ProjectorInput : std::uint8_t { position, normal, reflection };
enum class Axis : std::uint8_t { x, y, z };
enum class PassAspect : std::uint8_t { color, depth };

// ---- framebuffer, viewport, scissor ----
struct Clear {
  Vec4 color{0, 0, 0, 1};
  float depth = 1.0f;
  std::uint32_t stencil = 0;
  bool operator==(const Clear&) const = default;
};

struct Framebuffer {
  std::uint32_t width = 64, height = 64;
  ColorFormat color = ColorFormat::rgba8;
  DepthFormat depth = DepthFormat::none;
  bool stencil = false;  // an 8-bit stencil plane
  std::uint32_t samples = 1;
  Clear clear;
  bool operator==(const Framebuffer&) const = default;
};

// Vulkan VkViewport. Absent: the whole framebuffer with depth range [0, 1].
struct Viewport {
  float x = 0, y = 0, width = 0, height = 0;  // pixels; negative height flips y
  float min_depth = 0, max_depth = 1;
  bool operator==(const Viewport&) const = default;
};

// Vulkan VkRect2D scissor. Absent: the whole framebuffer.
struct Scissor {
  std::int32_t x = 0, y = 0;
  std::uint32_t width = 0, height = 0;
  bool operator==(const Scissor&) const = default;
};

// ---- camera ----
struct LookAt {
  Vec3 eye{0, 0, 3}, target{0, 0, 0}, up{0, 1, 0};
  bool operator==(const LookAt&) const = default;
};
// Right-handed view space looking down -z; Vulkan clip space (y down, z in [0, w]).
struct Perspective {
  float fovy_deg = 60, aspect = 1, near = 0.1f, far = 100;
  bool operator==(const Perspective&) const = default;
};
struct Ortho {
  float left = -1, right = 1, bottom = -1, top = 1, near = 0.1f, far = 100;
  bool operator==(const Ortho&) const = default;
};
struct Camera {
  std::variant<LookAt, Mat4> view = LookAt{};
  std::variant<Perspective, Ortho, Mat4> projection = Perspective{};
  bool operator==(const Camera&) const = default;
};

// ---- lights and materials (the seeds' equations, docs/scene-format.md) ----
struct Light {
  LightType type = LightType::ambient;
  Vec3 color{1, 1, 1};
  Vec3 position{0, 0, 0};           // point, spot: world space
  Vec3 direction{0, 0, -1};         // directional, spot: the direction the light travels
  std::optional<Vec3> attenuation;  // [c1,c2,c3]: f_att = min(1, 1/(c1 + c2 d + c3 d^2))
  float exponent = 0;               // spot: max(-L.D, 0)^exponent inside the cone
  float cutoff_deg = 180;           // spot: half-angle of the cone, degrees
  bool operator==(const Light&) const = default;
};

struct Material {
  Vec3 ambient{1, 1, 1}, diffuse{1, 1, 1}, specular{0, 0, 0};
  float shininess = 1;
  float alpha = 1;
  bool operator==(const Material&) const = default;
};

// ---- textures and samplers ----
// checker: texel (x,y) is `a` when x/size + y/size (integer division) is even, else `b`.
struct Checker {
  std::uint32_t size = 1;
  Vec4 a{1, 1, 1, 1}, b{0, 0, 0, 1};
  bool operator==(const Checker&) const = default;
};
// gradient: linear from `from` at texel 0 to `to` at the last texel along `axis`
// (t = x / (width-1), or y / (height-1); t = 0 for a 1-texel axis).
struct Gradient {
  Vec4 from{0, 0, 0, 1}, to{1, 1, 1, 1};
  Axis axis = Axis::x;
  bool operator==(const Gradient&) const = default;
};
// texel_ids: every texel encodes its own coordinates and mip level (scene/texture.hpp documents
// the encoding), so the texel a target fetched can be read back exactly.
struct TexelIds {
  bool operator==(const TexelIds&) const = default;
};
// data: width*height RGBA values in [0, 1] (rgba8: stored as round(v*255)), row-major, top row
// first. Mip levels given in the scene are further Data entries in Texture::levels.
struct TexelData {
  std::vector<Vec4> texels;
  bool operator==(const TexelData&) const = default;
};
// file: read with OpenImageIO (scene/image.hpp); path relative to the scene file's folder.
struct TexelFile {
  std::string path;
  bool operator==(const TexelFile&) const = default;
};
// pass: the colour attachment of one of the scene's passes as that pass leaves it (its size and
// format are the pass framebuffer's; docs/scene-format.md "passes"), or (aspect depth) its depth
// attachment as an rgba32f texture of texels (d, 0, 0, 1): d16/d24 float(k / (2^n - 1)), d32f the
// float (a shadow map, docs/scene-format.md "shadow").
struct PassOutput {
  std::string pass;
  PassAspect aspect = PassAspect::color;
  bool operator==(const PassOutput&) const = default;
};

enum class MipmapSource : std::uint8_t { none, generate, levels };

struct Texture {
  std::uint32_t width = 1, height = 1;
  TextureFormat format = TextureFormat::rgba8;
  std::variant<Checker, Gradient, TexelIds, TexelData, TexelFile, PassOutput> source = Checker{};
  MipmapSource mipmaps = MipmapSource::none;
  std::vector<TexelData> levels;  // levels 1.. when mipmaps == levels
  bool operator==(const Texture&) const = default;
};

struct Sampler {
  std::array<AddressMode, 2> address{AddressMode::repeat, AddressMode::repeat};  // u, v
  Vec4 border{0, 0, 0, 1};
  Filter mag = Filter::nearest, min = Filter::nearest;
  MipMode mip = MipMode::none;
  float lod_bias = 0, min_lod = 0, max_lod = 1000;
  float anisotropy = 1;  // 1 = off
  bool operator==(const Sampler&) const = default;
};

// ---- per-draw state ----
struct DepthBias {
  float constant = 0, slope = 0, clamp = 0;  // Vulkan depthBiasConstantFactor/SlopeFactor/Clamp
  bool operator==(const DepthBias&) const = default;
};
struct DepthState {
  bool test = true, write = true;
  CompareOp compare = CompareOp::less;
  std::optional<DepthBias> bias;
  bool clamp = false;  // depthClampEnable (turns near/far clipping off)
  bool operator==(const DepthState&) const = default;
};
struct StencilFace {
  StencilOp fail = StencilOp::keep, pass = StencilOp::keep, depth_fail = StencilOp::keep;
  CompareOp compare = CompareOp::always;
  std::uint32_t compare_mask = 0xff, write_mask = 0xff, reference = 0;
  bool operator==(const StencilFace&) const = default;
};
struct StencilState {
  StencilFace front, back;
  bool operator==(const StencilState&) const = default;
};
// Alpha test (GL semantics): the fragment passes when alpha OP reference.
struct AlphaTest {
  CompareOp compare = CompareOp::always;
  float reference = 0;
  bool operator==(const AlphaTest&) const = default;
};
struct BlendEquation {
  BlendFactor src = BlendFactor::one, dst = BlendFactor::zero;
  BlendOp op = BlendOp::add;
  bool operator==(const BlendEquation&) const = default;
};
struct Blend {
  BlendEquation color, alpha;
  Vec4 constant{0, 0, 0, 0};
  bool operator==(const Blend&) const = default;
};
struct ColorWriteMask {
  bool r = true, g = true, b = true, a = true;
  bool all() const { return r && g && b && a; }
  bool operator==(const ColorWriteMask&) const = default;
};

struct State {
  CullMode cull = CullMode::none;
  FrontFace front_face = FrontFace::ccw;
  PolygonMode polygon_mode = PolygonMode::fill;
  ProvokingVertex provoking_vertex = ProvokingVertex::first;
  Interpolation interpolation = Interpolation::perspective;
  float line_width = 1;  // pixels
  float point_size = 1;  // pixels
  std::optional<DepthState> depth;
  std::optional<StencilState> stencil;
  std::optional<AlphaTest> alpha_test;
  std::optional<Blend> blend;
  ColorWriteMask write_mask;
  bool operator==(const State&) const = default;
};

struct Shading {
  ShadingModel model = ShadingModel::unlit;
  Reflection reflection = Reflection::lambert;
  std::string material;  // key of Scene::materials; empty: the default Material
  NormalSource normals = NormalSource::given;
  bool operator==(const Shading&) const = default;
};

struct Projector {
  ProjectorType type = ProjectorType::uv;
  // object-space position or normal, or the world-space reflection vector (environment maps)
  ProjectorInput input = ProjectorInput::position;
  Axis axis = Axis::z;  // planar: projection axis; cylindrical: the cylinder's axis
  bool operator==(const Projector&) const = default;
};

// An environment map: a projector (not uv, which reads vertices/uv) of the reflection vector.
inline bool is_environment_map(const Projector& p) {
  return p.type != ProjectorType::uv && p.input == ProjectorInput::reflection;
}

struct TextureBinding {
  std::string texture, sampler;  // keys of Scene::textures / Scene::samplers
  TextureFunction function = TextureFunction::modulate;
  Projector projector;
  bool operator==(const TextureBinding&) const = default;
};

// A height map: the red channel of a texture, sampled at level of detail 0, times `scale`.
// - A displacement map (object draws): each vertex moves along its unit object-space normal by
//   scale * h at the vertex's uv, before the vertex transform (docs/scene-format.md,
//   "displacement").
// - A bump map (Phong-lit draws): each fragment's unit normal tilts against the height's central
//   differences one texel either side of its uv, along the tangent and bitangent
//   (docs/scene-format.md, "bump").
struct HeightMap {
  std::string texture, sampler;  // keys of Scene::textures / Scene::samplers
  float scale = 1;
  bool operator==(const HeightMap&) const = default;
};
using Displacement = HeightMap;

// The texture binding a height map samples through (the uv projector, modulate).
TextureBinding height_map_binding(const HeightMap& m);

// One texel of a texture's base level in normalised coordinates, as floats: (float(1 / width),
// float(1 / height)) (a bump map's difference step).
std::array<float, 2> texel_step(const Texture& t);

// A shadow map (Phong-lit draws): light `light`'s diffuse and specular terms count only where the
// fragment is lit: with c = matrix * (P, 1) of its world position P, (s, t, z) = c.xyz / c.w,
// lit when z - bias <= the red channel of `texture` sampled with `sampler` at (s, t), level of
// detail 0 (docs/scene-format.md "shadow").
// `matrix` maps world space to the shadow texture's (s w, t w, z w, w); absent, it is the shadow
// texture's pass's (a depth pass output: shadow_matrix), which stage() fills in.
struct Shadow {
  std::string texture, sampler;  // keys of Scene::textures / Scene::samplers
  std::uint32_t light = 0;       // index into Scene::lights (not an ambient light)
  float bias = 0;                // depth units
  std::optional<Mat4> matrix;
  bool operator==(const Shadow&) const = default;
};

// The texture binding a shadow map samples through (the uv projector, replace).
TextureBinding shadow_binding(const Shadow& m);

// Vertex attributes; each present array has one entry per vertex.
struct Vertices {
  std::vector<Vec4> position;        // clip: (x,y,z,w); object: (x,y,z[,1])
  std::vector<Vec4> color;           // RGBA, default white
  std::vector<Vec3> normal;          // object space (object draws) or world space (clip draws)
  std::vector<Vec2> uv;              // texture coordinates (s, t)
  std::vector<Vec3> world_position;  // clip draws only: where the vertex is lit
  std::vector<Vec3> tangent;         // bump maps: the direction of increasing s (object or world space, as normal)
  bool operator==(const Vertices&) const = default;
};

struct Draw {
  Topology topology = Topology::triangle_list;
  Space space = Space::clip;
  std::optional<Mat4> model;  // object draws; absent = identity
  Vertices vertices;
  std::optional<std::vector<std::uint32_t>> indices;
  State state;
  std::optional<Shading> shading;
  std::optional<TextureBinding> texture;
  std::optional<Displacement> displacement;
  std::optional<HeightMap> bump;
  std::optional<Shadow> shadow;
  bool operator==(const Draw&) const = default;
};

// A pass: a rendering of its own draws into its own framebuffer before the scene's draws, with
// the scene's lights, materials, samplers and textures; its colour attachment is the texture of
// the scene's textures whose source is PassOutput{name} (later passes and the scene's draws
// sample it).
struct Pass {
  std::string name;
  Framebuffer framebuffer;
  std::optional<Viewport> viewport;
  std::optional<Scissor> scissor;
  std::optional<Camera> camera;
  std::vector<Draw> draws;
  bool operator==(const Pass&) const = default;
};

struct Scene {
  std::string name;
  Framebuffer framebuffer;
  std::optional<Viewport> viewport;
  std::optional<Scissor> scissor;
  std::optional<Camera> camera;
  std::vector<Light> lights;
  std::map<std::string, Material> materials;
  std::map<std::string, Texture> textures;
  std::map<std::string, Sampler> samplers;
  std::vector<Pass> passes;  // rendered in order before `draws`
  std::vector<Draw> draws;
  // Folder that relative texture file paths resolve against (the scene file's folder). Not part
  // of the document: never written to JSON.
  std::string base_dir;
  bool operator==(const Scene&) const = default;
};

// Where scene light `light` sits among the lights that are not ambient (the order every
// renderer's list of directional, point and spot lights keeps): the shadowed light's index there.
std::size_t non_ambient_index(const Scene& s, std::uint32_t light);

// The viewport and scissor in effect: the scene's, or the whole framebuffer.
Viewport effective_viewport(const Scene& s);
Scissor effective_scissor(const Scene& s);

// Vertices per primitive for a topology's primitive class (1, 2 or 3).
int vertices_per_primitive(Topology t);
// Number of primitives `count` vertex references make (0 where incomplete).
std::size_t primitive_count(Topology t, std::size_t count);
bool is_triangle(Topology t);
bool is_line(Topology t);

}  // namespace rasterproof::scene
