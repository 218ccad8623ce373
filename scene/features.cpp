#include "scene/features.hpp"

#include <array>
#include <cmath>

#include "scene/passes.hpp"

namespace rasterproof::scene {

namespace {
constexpr auto kNames = std::to_array<std::string_view>({
#define RP_X(f) #f,
    RP_FEATURES(RP_X)
#undef RP_X
});
static_assert(kNames.size() == kFeatureCount);

template <std::size_t N>
bool any_nonfinite(const std::vector<std::array<float, N>>& v) {
  for (const auto& a : v)
    for (float f : a)
      if (!std::isfinite(f)) return true;
  return false;
}

bool blend_uses_constant(BlendFactor f) {
  return f == BlendFactor::constant_color || f == BlendFactor::one_minus_constant_color ||
         f == BlendFactor::constant_alpha || f == BlendFactor::one_minus_constant_alpha;
}

bool stencil_face_active(const StencilFace& f) {
  return !(f.compare == CompareOp::always && f.fail == StencilOp::keep && f.pass == StencilOp::keep &&
           f.depth_fail == StencilOp::keep);
}
}  // namespace

std::string_view to_string(Feature f) { return kNames[static_cast<std::size_t>(f)]; }

std::vector<Feature> FeatureSet::list() const {
  std::vector<Feature> out;
  for (std::size_t i = 0; i < kFeatureCount; ++i)
    if (bits_.test(i)) out.push_back(static_cast<Feature>(i));
  return out;
}

std::string FeatureSet::to_string() const {
  std::string s;
  for (Feature f : list()) {
    if (!s.empty()) s += ' ';
    s += scene::to_string(f);
  }
  return s;
}

namespace {

using F = Feature;

// The primitives drawn and how: topology, polygon mode, widths and sizes, indices, space,
// vertex colours, culling, provoking vertex and interpolation.
void primitive_features(const Draw& d, FeatureSet& f) {
  if (is_triangle(d.topology)) {
    f.add(F::triangles);
    if (d.state.polygon_mode == PolygonMode::line) f.add(F::polygon_mode_line);
    if (d.state.polygon_mode == PolygonMode::point) f.add(F::polygon_mode_point);
  } else if (is_line(d.topology)) {
    f.add(F::lines);
  } else {
    f.add(F::points);
  }
  const bool lines_drawn =
      is_line(d.topology) || (is_triangle(d.topology) && d.state.polygon_mode == PolygonMode::line);
  const bool points_drawn =
      d.topology == Topology::point_list || (is_triangle(d.topology) && d.state.polygon_mode == PolygonMode::point);
  if (lines_drawn && d.state.line_width != 1.0f) f.add(F::wide_lines);
  if (points_drawn && d.state.point_size != 1.0f) f.add(F::large_points);
  if (d.indices) f.add(F::indexed);
  if (d.space == Space::object) f.add(F::object_space);
  if (!d.vertices.color.empty()) f.add(F::vertex_color);
  if (is_triangle(d.topology)) {
    if (d.state.cull != CullMode::none) f.add(F::cull);
    if (d.state.front_face == FrontFace::cw &&
        (d.state.cull == CullMode::front || d.state.cull == CullMode::back || d.state.stencil))
      f.add(F::front_face_cw);
  }
  if (d.state.provoking_vertex == ProvokingVertex::last) f.add(F::provoking_last);
  if (d.state.interpolation == Interpolation::noperspective) f.add(F::noperspective);
  if (d.state.interpolation == Interpolation::flat) f.add(F::flat_interpolation);
}

// The per-fragment operations that take effect: depth, stencil, alpha test, blending, write mask.
void fragment_op_features(const Scene& s, const Draw& d, FeatureSet& f) {
  const bool has_depth = s.framebuffer.depth != DepthFormat::none;
  if (const auto& ds = d.state.depth) {
    if (has_depth && ds->test) {
      f.add(F::depth_test);
      if (ds->write) f.add(F::depth_write);
    }
    if (has_depth && ds->bias && (ds->bias->constant != 0 || ds->bias->slope != 0)) {
      f.add(F::depth_bias);
      if (ds->bias->clamp != 0) f.add(F::depth_bias_clamp);
    }
    if (ds->clamp) f.add(F::depth_clamp);
  }
  if (d.state.stencil && s.framebuffer.stencil &&
      (stencil_face_active(d.state.stencil->front) || stencil_face_active(d.state.stencil->back)))
    f.add(F::stencil_test);
  if (d.state.alpha_test && d.state.alpha_test->compare != CompareOp::always) f.add(F::alpha_test);
  if (const auto& b = d.state.blend) {
    f.add(F::blend);
    if (blend_uses_constant(b->color.src) || blend_uses_constant(b->color.dst) || blend_uses_constant(b->alpha.src) ||
        blend_uses_constant(b->alpha.dst))
      f.add(F::blend_constant);
    auto mm = [](BlendOp o) { return o == BlendOp::min || o == BlendOp::max; };
    if (mm(b->color.op) || mm(b->alpha.op)) f.add(F::blend_min_max);
  }
  if (!d.state.write_mask.all()) f.add(F::write_mask);
}

// A lit draw's lighting: its shading model, the scene's lights, the reflection terms, normals.
void lighting_features(const Scene& s, const Shading& sh, FeatureSet& f) {
  f.add(F::lighting);
  switch (sh.model) {
    case ShadingModel::flat: f.add(F::shading_flat); break;
    case ShadingModel::gouraud: f.add(F::shading_gouraud); break;
    case ShadingModel::phong: f.add(F::shading_phong); break;
    case ShadingModel::unlit: break;
  }
  Material m;
  if (auto it = s.materials.find(sh.material); it != s.materials.end()) m = it->second;
  const bool specular = m.specular != Vec3{0, 0, 0};
  bool any_directional_or_positional = false;
  for (const Light& l : s.lights) {
    switch (l.type) {
      case LightType::ambient: f.add(F::light_ambient); break;
      case LightType::directional: f.add(F::light_directional); break;
      case LightType::point: f.add(F::light_point); break;
      case LightType::spot: f.add(F::light_spot); break;
    }
    if (l.type != LightType::ambient) {
      any_directional_or_positional = true;
      if (l.attenuation && l.type != LightType::directional) f.add(F::attenuation);
    }
  }
  if (any_directional_or_positional) {
    f.add(F::reflection_lambert);
    if (specular) {
      f.add(F::specular);
      if (sh.reflection == Reflection::phong) f.add(F::reflection_phong);
      if (sh.reflection == Reflection::blinn_phong) f.add(F::reflection_blinn_phong);
    }
  }
  if (sh.normals == NormalSource::average) f.add(F::average_normals);
}

// A sampler's filtering, level of detail and address modes.
void sampler_features(const Sampler& sm, FeatureSet& f) {
  if (sm.mag == Filter::linear || sm.min == Filter::linear) f.add(F::filter_linear);
  if (sm.mip == MipMode::nearest) f.add(F::mip_nearest);
  if (sm.mip == MipMode::linear) f.add(F::mip_linear);
  if (sm.anisotropy > 1) f.add(F::anisotropy);
  if (sm.lod_bias != 0) f.add(F::lod_bias);
  for (AddressMode a : sm.address) {
    switch (a) {
      case AddressMode::repeat: f.add(F::address_repeat); break;
      case AddressMode::mirrored_repeat: f.add(F::address_mirrored_repeat); break;
      case AddressMode::clamp_to_edge: f.add(F::address_clamp_to_edge); break;
      case AddressMode::clamp_to_border: f.add(F::address_clamp_to_border); break;
      case AddressMode::mirror_clamp_to_edge: f.add(F::address_mirror_clamp_to_edge); break;
    }
  }
}

// A textured draw's texturing: its function, its projector, the texture's format, source and
// mipmaps, and the sampler's.
void texture_features(const Scene& s, const TextureBinding& tb, FeatureSet& f) {
  f.add(F::texture);
  switch (tb.function) {
    case TextureFunction::replace: f.add(F::texfunc_replace); break;
    case TextureFunction::modulate: f.add(F::texfunc_modulate); break;
    case TextureFunction::decal: f.add(F::texfunc_decal); break;
    case TextureFunction::add: f.add(F::texfunc_add); break;
  }
  switch (tb.projector.type) {
    case ProjectorType::uv: f.add(F::projector_uv); break;
    case ProjectorType::planar: f.add(F::projector_planar); break;
    case ProjectorType::cylindrical: f.add(F::projector_cylindrical); break;
    case ProjectorType::spherical: f.add(F::projector_spherical); break;
    case ProjectorType::cube: f.add(F::projector_cube); break;
    case ProjectorType::sphere_map: f.add(F::projector_sphere_map); break;
  }
  if (is_environment_map(tb.projector)) f.add(F::environment_map);
  if (auto it = s.textures.find(tb.texture); it != s.textures.end()) {
    const Texture& t = it->second;
    if (t.format == TextureFormat::rgba32f) f.add(F::texture_rgba32f);
    if (std::holds_alternative<TexelFile>(t.source)) f.add(F::texture_file);
    if (std::holds_alternative<PassOutput>(t.source)) f.add(F::pass_texture);
    if (t.mipmaps != MipmapSource::none) f.add(F::mipmaps);
  }
  if (auto it = s.samplers.find(tb.sampler); it != s.samplers.end()) sampler_features(it->second, f);
}

// A height map (a displacement or bump map): its feature, its texture's format and source and its
// sampler's.
void height_map_features(const Scene& s, const HeightMap& m, Feature which, FeatureSet& f) {
  f.add(which);
  if (auto it = s.textures.find(m.texture); it != s.textures.end()) {
    if (it->second.format == TextureFormat::rgba32f) f.add(F::texture_rgba32f);
    if (std::holds_alternative<TexelFile>(it->second.source)) f.add(F::texture_file);
    if (it->second.mipmaps != MipmapSource::none) f.add(F::mipmaps);
  }
  if (auto it = s.samplers.find(m.sampler); it != s.samplers.end()) sampler_features(it->second, f);
}

// A non-finite number among the vertices' attributes or in the model matrix.
void nonfinite_features(const Draw& d, FeatureSet& f) {
  const Vertices& v = d.vertices;
  if (any_nonfinite(v.position) || any_nonfinite(v.color) || any_nonfinite(v.normal) || any_nonfinite(v.uv) ||
      any_nonfinite(v.world_position) || any_nonfinite(v.tangent))
    f.add(F::nonfinite);
  if (d.model)
    for (const auto& row : *d.model)
      for (float x : row)
        if (!std::isfinite(x)) f.add(F::nonfinite);
}

}  // namespace

FeatureSet draw_features(const Scene& s, const Draw& d) {
  FeatureSet f;
  primitive_features(d, f);
  fragment_op_features(s, d, f);
  if (const auto& sh = d.shading; sh && sh->model != ShadingModel::unlit) lighting_features(s, *sh, f);
  if (const auto& tb = d.texture) texture_features(s, *tb, f);
  if (const auto& m = d.displacement) height_map_features(s, *m, F::displacement_map, f);
  if (const auto& m = d.bump) height_map_features(s, *m, F::bump_map, f);
  if (const auto& m = d.shadow) {
    height_map_features(s, HeightMap{m->texture, m->sampler, 1}, F::shadow_map, f);
    if (auto it = s.textures.find(m->texture); it != s.textures.end())
      if (std::holds_alternative<PassOutput>(it->second.source)) f.add(F::pass_texture);
  }
  nonfinite_features(d, f);
  return f;
}

FeatureSet features(const Scene& s) {
  FeatureSet f;
  using F = Feature;
  if (s.framebuffer.color == ColorFormat::rgba32f) f.add(F::color_rgba32f);
  switch (s.framebuffer.depth) {
    case DepthFormat::d16: f.add(F::depth_d16); break;
    case DepthFormat::d24: f.add(F::depth_d24); break;
    case DepthFormat::d32f: f.add(F::depth_d32f); break;
    case DepthFormat::none: break;
  }
  if (s.framebuffer.stencil) f.add(F::stencil_buffer);
  if (s.framebuffer.samples > 1) f.add(F::multisample);
  if (s.viewport) {
    const Viewport& v = *s.viewport;
    if (v.x != 0 || v.y != 0 || v.width != float(s.framebuffer.width) ||
        std::fabs(v.height) != float(s.framebuffer.height))
      f.add(F::custom_viewport);
    if (v.height < 0) f.add(F::negative_viewport_height);
    if (v.min_depth != 0 || v.max_depth != 1) f.add(F::custom_depth_range);
  }
  if (s.scissor) {
    const Scissor& c = *s.scissor;
    if (c.x > 0 || c.y > 0 || std::int64_t(c.x) + c.width < s.framebuffer.width ||
        std::int64_t(c.y) + c.height < s.framebuffer.height)
      f.add(F::scissor);
  }
  if (s.camera) f.add(F::camera);
  for (const Draw& d : s.draws) f |= draw_features(s, d);
  if (!std::isfinite(s.framebuffer.clear.depth)) f.add(F::nonfinite);
  for (float c : s.framebuffer.clear.color)
    if (!std::isfinite(c)) f.add(F::nonfinite);
  // A multi-pass scene uses what each of its passes uses (each a scene of its own: passes.hpp).
  if (!s.passes.empty()) f.add(F::multi_pass);
  for (std::size_t i = 0; i < s.passes.size(); ++i) f |= features(stage(s, i));
  return f;
}

}  // namespace rasterproof::scene
